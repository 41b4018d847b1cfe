#pragma once
// The command line on one parser, CLI11 (Debian's libcli11-dev): subcommands,
// `--opt value` and `--opt=value`, validation and a generated `--help` on every command.
// This file holds what every command shares: UsageError, validators that phrase problems
// the way the rest of incise does ("--step: expected a value in [0.001, 100], got 0"),
// parsers for the values they accept, and the registration of a command's run function.
// The catch ladder (runIncise) is the same for every command:
//   UsageError / CLI11 parse errors -> "incise CMD: message", the usage line, exit 2;
//   InputError and other std::exception -> "incise CMD: message", exit 1;
//   --help / -h -> the command's generated help, exit 0.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/scene.h"

namespace incise::app {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A subcommand of `root` with its one-line description; unknown options and surplus
// arguments are reported by runIncise as "unknown option --x" / "unexpected argument 'x'".
CLI::App& addCommand(CLI::App& root, const std::string& name, const std::string& description);
// What the command does once its arguments are parsed and validated; returns the exit code.
void onRun(CLI::App& command, std::function<int()> run);

// Validators (check the text before CLI11 converts it, so conversion cannot fail).
CLI::Validator numberIn(double lo, double hi);  // a finite number in [lo, hi]
CLI::Validator integerIn(long long lo, long long hi);
CLI::Validator imageSizeValue();  // WxH, each in [1, 16384]
// `count` comma-separated numbers ("X,Y,Z,R"); `minCount` < `count` allows shorter lists.
CLI::Validator numberList(size_t minCount, size_t count, const std::string& shape);
CLI::Validator labelList();  // "5,1": positive integers
// "a, b or c"
std::string orList(const std::vector<std::string>& names);
CLI::Validator oneOf(const std::vector<std::string>& names);  // "expected gl or cpu, got 'x'"
template <class E>
std::vector<std::string> enumNameList() {
  std::vector<std::string> v;
  for (const auto& n : EnumNames<E>::table) v.push_back(n.name);
  return v;
}
template <class E>
CLI::Validator enumValue() {
  return oneOf(enumNameList<E>());
}

// Parsers for text that passed the validators above (they throw UsageError otherwise,
// naming `flag`).
std::vector<double> parseNumbers(const std::string& flag, const std::string& text);
std::vector<int> parseLabels(const std::string& flag, const std::string& text);
void parseImageSize(const std::string& flag, const std::string& text, int& width, int& height);

// Builds the command tree from `commands` (app/commands.h) and runs `args` (without the
// program name) through it; returns the exit code.
using AddCommand = void (*)(CLI::App& root);
int runIncise(const std::vector<std::string>& args, const std::vector<AddCommand>& commands);
int runIncise(const std::vector<std::string>& args);  // the commands in kCommands

}  // namespace incise::app
