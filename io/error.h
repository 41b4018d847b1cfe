#pragma once
// Errors at the I/O boundary carry the file, the field and what was expected.
#include <stdexcept>
#include <string>

namespace incise {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, const std::string& problem)
      : std::runtime_error(compose(file, field, problem)), file_(std::move(file)), field_(std::move(field)) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  static std::string compose(const std::string& file, const std::string& field, const std::string& problem) {
    std::string s = file;
    if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
    return s.empty() ? problem : s + ": " + problem;
  }
  std::string file_, field_;
};

// Invariant checks inside the program (not user input): a bug if they fire.
[[noreturn]] void checkFailed(const char* expr, const char* file, int line, const std::string& msg);
#define INCISE_CHECK(cond, msg)                                           \
  do {                                                                    \
    if (!(cond)) ::incise::checkFailed(#cond, __FILE__, __LINE__, (msg)); \
  } while (0)

}  // namespace incise
