#include "app/arg_parser.h"

#include <cmath>
#include <sstream>

namespace incise::app {

ArgParser::ArgParser(const std::vector<std::string>& args, std::set<std::string> valued,
                     std::set<std::string> switches) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      const bool inlineValue = eq != std::string::npos;
      if (inlineValue) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (valued.count(name)) {
        if (!inlineValue) {
          if (i + 1 >= args.size()) throw UsageError("--" + name + ": expected a value");
          value = args[++i];
        }
        if (values_.count(name)) throw UsageError("--" + name + ": given twice");
        values_[name] = value;
      } else if (switches.count(name) && !inlineValue) {
        switchesSeen_.insert(name);
      } else {
        throw UsageError("unknown option --" + name);
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::optional<std::string> ArgParser::get(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string ArgParser::require(const std::string& flag) const {
  auto v = get(flag);
  if (!v) throw UsageError("--" + flag + " is required");
  return *v;
}

double ArgParser::number(const std::string& flag, double def, double lo, double hi) const {
  auto v = get(flag);
  if (!v) return def;
  size_t used = 0;
  double d = 0;
  try {
    d = std::stod(*v, &used);
  } catch (...) {
    used = 0;
  }
  if (used != v->size() || !std::isfinite(d))
    throw UsageError("--" + flag + ": expected a number, got '" + *v + "'");
  if (d < lo || d > hi) {
    std::ostringstream s;
    s << "--" << flag << ": expected a value in [" << lo << ", " << hi << "], got " << d;
    throw UsageError(s.str());
  }
  return d;
}

int ArgParser::integer(const std::string& flag, int def, int lo, int hi) const {
  const double d = number(flag, def, lo, hi);
  if (d != std::floor(d)) throw UsageError("--" + flag + ": expected an integer");
  return int(d);
}

void ArgParser::size(const std::string& flag, int& w, int& h) const {
  auto v = get(flag);
  if (!v) return;
  int a = 0, b = 0;
  char x = 0, extra = 0;
  std::istringstream s(*v);
  if (!(s >> a >> x >> b) || x != 'x' || (s >> extra) || a < 1 || b < 1 || a > 16384 || b > 16384)
    throw UsageError("--" + flag + ": expected WxH with sizes in [1, 16384], got '" + *v + "'");
  w = a;
  h = b;
}

std::vector<double> ArgParser::numbers(const std::string& flag) const {
  std::vector<double> out;
  auto v = get(flag);
  if (!v) return out;
  std::stringstream s(*v);
  std::string item;
  while (std::getline(s, item, ',')) {
    size_t used = 0;
    double d = 0;
    try {
      d = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    if (used != item.size() || !std::isfinite(d))
      throw UsageError("--" + flag + ": expected comma-separated numbers, got '" + *v + "'");
    out.push_back(d);
  }
  return out;
}

}  // namespace incise::app
