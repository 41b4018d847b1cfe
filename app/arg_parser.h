#pragma once
// A small command-line parser: positional arguments and `--flag [value]` options,
// every problem reported as a UsageError with the flag's name.
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace incise::app {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  // `valued`: flags that take a value; `switches`: flags that do not.
  ArgParser(const std::vector<std::string>& args, std::set<std::string> valued, std::set<std::string> switches);
  bool has(const std::string& flag) const { return values_.count(flag) || switchesSeen_.count(flag); }
  std::optional<std::string> get(const std::string& flag) const;
  std::string require(const std::string& flag) const;
  double number(const std::string& flag, double def, double lo, double hi) const;
  int integer(const std::string& flag, int def, int lo, int hi) const;
  // "WxH"
  void size(const std::string& flag, int& w, int& h) const;
  // Comma-separated numbers.
  std::vector<double> numbers(const std::string& flag) const;
  const std::vector<std::string>& positional() const { return positional_; }
  bool help() const { return help_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> switchesSeen_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace incise::app
