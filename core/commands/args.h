#pragma once
// A small, strict command-line parser for headless commands: declared options only,
// unknown options and missing values are usage errors.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/error.h"

namespace s4d::cli {

class UsageError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

class ArgParser {
 public:
  // Declare before parse(): an option takes a value (--out DIR), a flag does not (--json).
  ArgParser& option(const std::string& name);
  ArgParser& flag(const std::string& name);
  // Throws UsageError on unknown options, missing values, or a wrong positional count.
  void parse(const std::vector<std::string>& args, std::size_t minPositional,
             std::size_t maxPositional);

  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback = {}) const;
  std::string require(const std::string& name) const;
  double getDouble(const std::string& name, double fallback) const;
  long long getInt(const std::string& name, long long fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::set<std::string> options_, flags_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace s4d::cli
