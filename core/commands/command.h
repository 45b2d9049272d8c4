#pragma once
// Headless commands: `sloper4d-studio --headless NAME [args]`. Each command is a plain
// function over its arguments and output streams; the app only dispatches (no Qt here).
// Exit codes tell success, bad input and internal errors apart, for batch schedulers.

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/job.h"

namespace s4d::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;  // a bug or an unexpected failure
inline constexpr int kExitUsage = 2;          // unknown command, bad or missing options
inline constexpr int kExitBadInput = 3;       // the input files are missing or invalid
inline constexpr int kExitCancelled = 4;

struct CommandContext {
  std::vector<std::string> args;  // after the command name
  std::ostream& out;
  std::ostream& err;
  JobContext& job;
};

struct CommandInfo {
  std::string name;
  std::string summary;  // one line for `--headless help`
  std::string usage;    // full usage text for `--headless help NAME` and usage errors
  int (*run)(CommandContext&) = nullptr;
};

void registerCommand(CommandInfo info);
const std::vector<CommandInfo>& commands();
const CommandInfo* findCommand(std::string_view name);

// Registers every built-in command once (idempotent). Each command file provides a
// register function, called from builtin_commands.cpp.
void registerBuiltinCommands();

// Runs one command with the error policy: UsageError -> usage text and kExitUsage,
// OutputExists (an output without --force) -> message and kExitUsage,
// FormatError, InvalidArgument (a value from the data refused) and filesystem errors (an
// output path that cannot be made) -> message and kExitBadInput, Cancelled -> kExitCancelled,
// other exceptions -> kExitInternalError.
int runCommand(const CommandInfo& command, CommandContext& context);

}  // namespace s4d::cli
