#pragma once
// Running the `incise` binary as a user does, for the command-line tests.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace incise::test {

struct CommandResult {
  int code;
  std::string output;  // stdout and stderr
};

inline CommandResult runIncise(const std::string& args) {
  const std::string cmd = std::string(INCISE_EXE) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), out};
}

// A fresh folder per test program and `name`.
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("incise-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace incise::test
