#include "core/commands/args.h"

#include <cstdlib>

namespace s4d::cli {

ArgParser& ArgParser::option(const std::string& name) {
  options_.insert(name);
  return *this;
}

ArgParser& ArgParser::flag(const std::string& name) {
  flags_.insert(name);
  return *this;
}

void ArgParser::parse(const std::vector<std::string>& args, std::size_t minPositional,
                      std::size_t maxPositional) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      const bool inlineValue = eq != std::string::npos;
      if (inlineValue) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (flags_.count(name)) {
        if (inlineValue) throw UsageError("option --" + name + " takes no value");
        values_[name] = "1";
      } else if (options_.count(name)) {
        if (!inlineValue) {
          if (i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value");
          value = args[++i];
        }
        values_[name] = value;
      } else {
        throw UsageError("unknown option --" + name);
      }
    } else {
      positional_.push_back(a);
    }
  }
  if (positional_.size() < minPositional)
    throw UsageError("missing argument (expected at least " + std::to_string(minPositional) + ")");
  if (positional_.size() > maxPositional)
    throw UsageError("unexpected argument '" + positional_[maxPositional] + "'");
}

bool ArgParser::has(const std::string& name) const { return values_.count(name) > 0; }

std::string ArgParser::get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::string ArgParser::require(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("missing required option --" + name);
  return it->second;
}

double ArgParser::getDouble(const std::string& name, double fallback) const {
  if (!has(name)) return fallback;
  const std::string v = get(name);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') throw UsageError("option --" + name + " needs a number, got '" + v + "'");
  return d;
}

long long ArgParser::getInt(const std::string& name, long long fallback) const {
  if (!has(name)) return fallback;
  const std::string v = get(name);
  char* end = nullptr;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0')
    throw UsageError("option --" + name + " needs a whole number, got '" + v + "'");
  return n;
}

}  // namespace s4d::cli
