#pragma once
// Runs a headless command through its registry entry, as `--headless NAME ARGS` does, and
// captures what it prints. Returns the exit code (-100 when no such command exists).
#include <sstream>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/commands/command.h"

namespace s4d::cli {

inline int runNamedCommand(const std::string& name, const std::vector<std::string>& args,
                           std::string& out, std::string& err) {
  registerBuiltinCommands();
  const CommandInfo* c = findCommand(name);
  if (!c) return -100;
  std::ostringstream o, e;
  NullJobContext job;
  CommandContext ctx{args, o, e, job};
  const int code = runCommand(*c, ctx);
  out = o.str();
  err = e.str();
  return code;
}

}  // namespace s4d::cli
