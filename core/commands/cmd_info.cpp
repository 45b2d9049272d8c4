// `--headless info SEQ [--json]`: what a sequence folder holds, stream by stream.
#include <ostream>

#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/sequence/sequence.h"

namespace s4d::cli {
namespace {

int runInfo(CommandContext& ctx) {
  ArgParser args;
  args.flag("json");
  args.parse(ctx.args, 1, 1);
  const auto seq = Sequence::open(args.positional()[0], {}, &ctx.job);
  ctx.out << (args.has("json") ? seq->summaryJson() : seq->summaryText()) << "\n";
  return kExitOk;
}

}  // namespace

void registerInfoCommand() {
  registerCommand({"info", "print what a sequence folder holds: per stream the count, span, rate, problems",
                   "info SEQ [--json]", &runInfo});
}

}  // namespace s4d::cli
