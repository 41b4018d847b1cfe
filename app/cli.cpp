#include "app/cli.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "io/error.h"

namespace incise::app {

namespace {

int& exitCode() {
  static int code = 0;
  return code;
}

std::string fmt(double d) {
  std::ostringstream s;
  s << d;
  return s.str();
}

bool toNumber(const std::string& s, double& d) {
  size_t used = 0;
  try {
    d = std::stod(s, &used);
  } catch (...) {
    return false;
  }
  return used == s.size() && std::isfinite(d);
}

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> items;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) items.push_back(item);
  if (!s.empty() && s.back() == ',') items.push_back("");
  return items;
}

constexpr const char* kFooter =
    "`incise COMMAND --help` describes each command. With no options, `incise render --out F.png`\n"
    "renders the built-in default scene (the paper's Fig. 9 cube cut by a sphere).";

void printUsageError(const CLI::App* command, const std::string& message) {
  if (!command) {
    std::cerr << "incise: " << message << "\n(see incise --help)\n";
    return;
  }
  const std::string name = "incise " + command->get_name();
  std::cerr << name << ": " << message << "\n"
            << CLI::Formatter().make_usage(command, name) << "(see " << name << " --help)\n";
}

}  // namespace

CLI::App& addCommand(CLI::App& root, const std::string& name, const std::string& description) {
  CLI::App* cmd = root.add_subcommand(name, description);
  cmd->allow_extras();  // reported by onRun's wrapper, in incise's words
  return *cmd;
}

void onRun(CLI::App& command, std::function<int()> run) {
  CLI::App* cmd = &command;
  command.callback([cmd, run] {
    const std::vector<std::string> extra = cmd->remaining();
    if (!extra.empty()) {
      const std::string& x = extra.front();
      if (x.size() > 1 && x[0] == '-') throw UsageError("unknown option " + x.substr(0, x.find('=')));
      throw UsageError("unexpected argument '" + x + "'");
    }
    exitCode() = run();
  });
}

CLI::Validator numberIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double d = 0;
        if (!toNumber(s, d)) return "expected a number, got '" + s + "'";
        if (d < lo || d > hi) return "expected a value in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d);
        return {};
      },
      "[" + fmt(lo) + ", " + fmt(hi) + "]");
}

CLI::Validator integerIn(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double d = 0;
        if (!toNumber(s, d) || d != std::floor(d)) return "expected an integer, got '" + s + "'";
        if (d < double(lo) || d > double(hi))
          return "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + fmt(d);
        return {};
      },
      "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator imageSizeValue() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        int w = 0, h = 0;
        try {
          parseImageSize("", s, w, h);
        } catch (const UsageError&) {
          return "expected WxH with sizes in [1, 16384], got '" + s + "'";
        }
        return {};
      },
      "");
}

CLI::Validator numberList(size_t minCount, size_t count, const std::string& shape) {
  return CLI::Validator(
      [minCount, count, shape](std::string& s) -> std::string {
        const auto items = splitCommas(s);
        bool ok = items.size() >= minCount && items.size() <= count;
        double d = 0;
        for (const auto& i : items) ok = ok && toNumber(i, d);
        if (!ok) return "expected " + shape + " (comma-separated numbers), got '" + s + "'";
        return {};
      },
      "");
}

CLI::Validator labelList() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto items = splitCommas(s);
        bool ok = !items.empty();
        for (const auto& i : items) {
          double d = 0;
          ok = ok && toNumber(i, d) && d == std::floor(d) && d >= 1 && d <= double(1 << 30);
        }
        if (!ok) return "expected label numbers N[,M...] (positive integers), got '" + s + "'";
        return {};
      },
      "");
}

std::string orList(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

CLI::Validator oneOf(const std::vector<std::string>& names) {
  std::string bar;
  for (const auto& n : names) bar += (bar.empty() ? "" : "|") + n;
  const std::string list = orList(names);
  return CLI::Validator(
      [names, list](std::string& s) -> std::string {
        for (const auto& n : names)
          if (s == n) return {};
        return "expected " + list + ", got '" + s + "'";
      },
      "");
}

std::vector<double> parseNumbers(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  for (const auto& item : splitCommas(text)) {
    double d = 0;
    if (!toNumber(item, d)) throw UsageError(flag + ": expected comma-separated numbers, got '" + text + "'");
    out.push_back(d);
  }
  return out;
}

std::vector<int> parseLabels(const std::string& flag, const std::string& text) {
  std::vector<int> out;
  for (double d : parseNumbers(flag, text)) {
    if (d != std::floor(d) || d < 1 || d > double(1 << 30))
      throw UsageError(flag + ": expected positive label numbers, got '" + text + "'");
    out.push_back(int(d));
  }
  return out;
}

void parseImageSize(const std::string& flag, const std::string& text, int& width, int& height) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  std::istringstream s(text);
  if (!(s >> a >> x >> b) || x != 'x' || (s >> extra) || a < 1 || b < 1 || a > 16384 || b > 16384)
    throw UsageError(flag + ": expected WxH with sizes in [1, 16384], got '" + text + "'");
  width = a;
  height = b;
}

int runIncise(const std::vector<std::string>& args) {
  return runIncise(args, std::vector<AddCommand>(std::begin(kCommands), std::end(kCommands)));
}

int runIncise(const std::vector<std::string>& args, const std::vector<AddCommand>& commands) {
  CLI::App root("incise: segmentation-driven volume clipping (Weiskopf, Engel, Ertl 2003)", "incise");
  root.footer(kFooter);
  root.require_subcommand(0, 1);
  for (AddCommand add : commands) add(root);
  if (args.empty()) {
    std::cout << root.help();
    return 2;
  }
  CLI::App* command = nullptr;
  for (CLI::App* sub : root.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == args[0]) command = sub;
  if (!command && !args[0].empty() && args[0][0] != '-') {
    std::cerr << "incise: unknown command '" << args[0] << "'\n" << root.help();
    return 2;
  }
  const std::string prefix = command ? "incise " + command->get_name() + ": " : "incise: ";
  exitCode() = 0;
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    root.parse(reversed);
    if (!command) {
      std::cerr << root.help();
      return 2;
    }
    return exitCode();
  } catch (const CLI::CallForHelp&) {
    std::cout << root.help();  // delegates to the command given
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << root.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ArgumentMismatch& e) {
    // CLI11 says "--tf: At Most 1 required but received 2" for an option given twice.
    std::string m = e.what();
    const auto at = m.find(": At Most 1 required");
    printUsageError(command, at == std::string::npos ? m : m.substr(0, at) + ": given more than once");
    return 2;
  } catch (const CLI::ParseError& e) {
    printUsageError(command, e.what());
    return 2;
  } catch (const UsageError& e) {
    printUsageError(command, e.what());
    return 2;
  } catch (const InputError& e) {
    std::cerr << prefix << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << prefix << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::app
