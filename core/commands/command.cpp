#include "core/commands/command.h"

#include <filesystem>
#include <ostream>

#include "core/base/json_text.h"
#include "core/base/log.h"
#include "core/commands/args.h"

namespace s4d::cli {
namespace {
std::vector<CommandInfo>& registry() {
  static std::vector<CommandInfo> r;
  return r;
}
}  // namespace

void registerCommand(CommandInfo info) {
  for (auto& c : registry())
    if (c.name == info.name) {
      c = std::move(info);
      return;
    }
  registry().push_back(std::move(info));
}

const std::vector<CommandInfo>& commands() {
  return registry();
}

const CommandInfo* findCommand(std::string_view name) {
  for (const auto& c : registry())
    if (c.name == name) return &c;
  return nullptr;
}

int runCommand(const CommandInfo& command, CommandContext& context) {
  try {
    return command.run(context);
  } catch (const UsageError& e) {
    context.err << "error: " << e.what() << "\nusage: " << command.usage << "\n";
    return kExitUsage;
  } catch (const FormatError& e) {
    context.err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const Cancelled&) {
    context.err << "cancelled\n";
    return kExitCancelled;
  } catch (const OutputExists& e) {  // the command line must change: --force or another --out
    context.err << "error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const InvalidArgument& e) {
    // The commands turn bad options into UsageError; what reaches here came from the data
    // (a value a computation refuses), so it is bad input.
    context.err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be made or written ("cannot create directories: Not
    // a directory [out/x]"); the message names the path.
    context.err << "error: " << escapeInvalidUtf8(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    context.err << "internal error: " << e.what() << "\n";
    log::error("command ", command.name, " failed: ", e.what());
    return kExitInternalError;
  }
}

}  // namespace s4d::cli
