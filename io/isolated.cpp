// A child process per batch of items (see isolated.h).
#include "io/isolated.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>

#include "io/error.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define INCISE_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define INCISE_ASAN 1
#endif

namespace incise {
namespace {

enum Kind : uint8_t { kBegin = 1, kOk = 2, kFailed = 3 };
constexpr size_t kHeader = 1 + 8 + 8;

void writeAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) ::_exit(3);  // the parent is gone
    p += w;
    n -= size_t(w);
  }
}

void send(int fd, Kind kind, uint64_t index, const std::string& payload) {
  char header[kHeader];
  header[0] = char(kind);
  const uint64_t size = payload.size();
  std::memcpy(header + 1, &index, 8);
  std::memcpy(header + 9, &size, 8);
  writeAll(fd, header, kHeader);
  writeAll(fd, payload.data(), payload.size());
}

uint64_t addressSpaceBytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0;
  statm >> pages;
  return pages * uint64_t(::sysconf(_SC_PAGESIZE));
}

[[noreturn]] void childMain(size_t start, size_t count, const std::function<std::string(size_t)>& work,
                            const IsolationLimits& limits, int out) {
  // Handlers the parent installed (libFuzzer's and the sanitizers' crash reporters, an
  // application's) must not run here: the child dies plainly and the parent reports it.
  for (const int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
  if (!underAddressSanitizer()) {
    const rlimit r{addressSpaceBytes() + limits.extraBytes, addressSpaceBytes() + limits.extraBytes};
    ::setrlimit(RLIMIT_AS, &r);
  }
  for (size_t i = start; i < count; ++i) {
    // stderr is a memory file the parent reads when the item dies: emptied per item.
    if (::ftruncate(2, 0) == 0) ::lseek(2, 0, SEEK_SET);
    send(out, kBegin, i, {});
    try {
      const std::string r = work(i);
      send(out, kOk, i, r);
    } catch (const InputError& e) {
      // field '\0' problem; the problem without the "file: field: " prefix the parent adds again
      std::string what = e.what();
      const std::string prefix = e.file().empty() ? "" : e.file() + ": " + (e.field().empty() ? "" : e.field() + ": ");
      if (what.compare(0, prefix.size(), prefix) == 0) what = what.substr(prefix.size());
      send(out, kFailed, i, e.field() + std::string(1, '\0') + what);
    } catch (const std::bad_alloc&) {
      send(out, kFailed, i,
           std::string(1, '\0') + "needs more memory than the bound of " + std::to_string(limits.extraBytes >> 20) +
               " MiB (corrupt size fields?)");
    } catch (const std::exception& e) {
      send(out, kFailed, i, std::string(1, '\0') + e.what());
    } catch (...) {
      send(out, kFailed, i, std::string(1, '\0') + "unknown exception");
    }
  }
  ::_exit(0);  // no atexit handlers or destructors of the parent's state
}

std::string signalName(int sig) {
  switch (sig) {
    case SIGABRT:
      return "SIGABRT (an assertion or abort inside the decoder)";
    case SIGSEGV:
      return "SIGSEGV (a crash inside the decoder)";
    case SIGBUS:
      return "SIGBUS (a crash inside the decoder)";
    case SIGFPE:
      return "SIGFPE (an arithmetic fault inside the decoder)";
    case SIGILL:
      return "SIGILL (a crash inside the decoder)";
    case SIGKILL:
      return "SIGKILL";
    default:
      return "signal " + std::to_string(sig);
  }
}

std::string seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

std::string lastLine(const std::string& text) {
  size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r' || text[end - 1] == ' ')) --end;
  const size_t begin = text.rfind('\n', end == 0 ? 0 : end - 1);
  std::string line =
      text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1));
  if (line.size() > 300) line = line.substr(0, 300) + "...";
  return line;
}

// One child's run over items [start, count); fills `results` and returns the index to resume at.
class Batch {
 public:
  Batch(size_t start, size_t count, const std::function<std::string(size_t)>& work, const IsolationLimits& limits,
        std::vector<IsolatedResult>& results, std::vector<bool>& finished, const std::function<void(size_t)>& done)
      : count_(count), limits_(limits), results_(results), finished_(finished), done_(done), next_(start) {
    int data[2];
    if (::pipe(data) != 0) throw std::runtime_error("cannot create a pipe for the decoder process");
    // A 1 MiB pipe (Linux's default maximum) instead of 64 KiB: a decoded slice crosses in a
    // few writes, not dozens of round trips between the two processes.
    ::fcntl(data[1], F_SETPIPE_SZ, 1 << 20);
    err_ = ::memfd_create("incise-decoder-stderr", MFD_CLOEXEC);
    std::fflush(stdout);
    std::fflush(stderr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("cannot start the decoder process (fork failed)");
    if (pid_ == 0) {
      ::close(data[0]);
      if (err_ >= 0) ::dup2(err_, 2);
      childMain(start, count, work, limits, data[1]);
    }
    ::close(data[1]);
    data_ = data[0];
  }
  ~Batch() {
    if (data_ >= 0) ::close(data_);
    if (err_ >= 0) ::close(err_);
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  size_t run() {
    using Clock = std::chrono::steady_clock;
    auto since = Clock::now();
    const auto bound = std::chrono::duration<double>(limits_.secondsPerItem);
    while (data_ >= 0) {
      const double left = std::chrono::duration<double>(bound - (Clock::now() - since)).count();
      if (left <= 0) return timedOut();
      pollfd fds[1] = {{data_, POLLIN, 0}};
      const int n = ::poll(fds, 1, int(left * 1000) + 1);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::runtime_error("poll failed while waiting for the decoder process");
      if (fds[0].revents & (POLLIN | POLLHUP)) {
        chunk_.resize(1 << 20);
        const ssize_t r = ::read(data_, chunk_.data(), chunk_.size());
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) {
          ::close(data_);
          data_ = -1;
          break;
        }
        buffer_.append(chunk_.data(), size_t(r));
        if (parse()) since = Clock::now();
      }
    }
    return childEnded();
  }

 private:
  // What the child wrote to stderr during the item it died in (the last 16 KiB).
  std::string childStderr() const {
    if (err_ < 0) return {};
    const off_t size = ::lseek(err_, 0, SEEK_END);
    if (size <= 0) return {};
    const off_t from = size > 16384 ? size - 16384 : 0;
    std::string text(size_t(size - from), '\0');
    const ssize_t r = ::pread(err_, text.data(), text.size(), from);
    text.resize(r > 0 ? size_t(r) : 0);
    return text;
  }

  // Consumes the complete messages in the buffer; true when an item began or ended.
  bool parse() {
    bool progressed = false;
    size_t at = 0;
    while (buffer_.size() - at >= kHeader) {
      uint64_t index = 0, size = 0;
      std::memcpy(&index, buffer_.data() + at + 1, 8);
      std::memcpy(&size, buffer_.data() + at + 9, 8);
      if (buffer_.size() - at - kHeader < size) break;
      const Kind kind = Kind(buffer_[at]);
      std::string payload = buffer_.substr(at + kHeader, size);
      at += kHeader + size;
      progressed = true;
      if (index >= count_) continue;
      if (kind == kBegin) {
        current_ = index;
        busy_ = true;
        continue;
      }
      IsolatedResult& r = results_[index];
      r.ok = kind == kOk;
      if (r.ok) {
        r.data = std::move(payload);
      } else {
        const size_t nul = payload.find('\0');
        r.field = payload.substr(0, nul);
        r.problem = nul == std::string::npos ? payload : payload.substr(nul + 1);
      }
      finish(index);
    }
    buffer_.erase(0, at);
    return progressed;
  }

  void finish(size_t index) {
    finished_[index] = true;
    busy_ = false;
    next_ = index + 1;
    if (done_) done_(index);
  }

  void fail(size_t index, const std::string& why) {
    results_[index].ok = false;
    results_[index].field = limits_.field;
    results_[index].problem = why;
    finish(index);
  }

  size_t timedOut() {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    const size_t index = busy_ ? current_ : next_;
    if (index < count_)
      fail(index, "the decoder took longer than " + seconds(limits_.secondsPerItem) +
                      " s and was stopped (corrupt or hostile file?)");
    return index + 1;
  }

  size_t childEnded() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (!busy_ && next_ >= count_) return count_;
    const size_t index = busy_ ? current_ : next_;
    std::string why;
    if (WIFSIGNALED(status))
      why = "the decoder died from " + signalName(WTERMSIG(status));
    else
      why = "the decoder process ended early (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    const std::string line = lastLine(childStderr());
    if (!line.empty()) why += ": " + line;
    fail(index, why);
    return index + 1;
  }

  size_t count_;
  const IsolationLimits& limits_;
  std::vector<IsolatedResult>& results_;
  std::vector<bool>& finished_;
  const std::function<void(size_t)>& done_;
  pid_t pid_ = -1;
  int data_ = -1, err_ = -1;
  std::string buffer_;
  std::vector<char> chunk_;
  size_t current_ = 0, next_ = 0;
  bool busy_ = false;
};

}  // namespace

bool underAddressSanitizer() {
#ifdef INCISE_ASAN
  return true;
#else
  return false;
#endif
}

std::vector<IsolatedResult> runIsolated(size_t count, const std::function<std::string(size_t)>& work,
                                        const IsolationLimits& limits, const std::function<void(size_t)>& done) {
  std::vector<IsolatedResult> results(count);
  std::vector<bool> finished(count, false);
  size_t start = 0;
  while (start < count) {
    Batch batch(start, count, work, limits, results, finished, done);
    start = batch.run();
    while (start < count && finished[start]) ++start;
  }
  return results;
}

}  // namespace incise
