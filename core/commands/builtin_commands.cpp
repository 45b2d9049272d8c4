#include "core/commands/builtin_commands.h"

#include "core/commands/command.h"

namespace s4d::cli {

void registerBuiltinCommands() {
  static bool done = false;
  if (done) return;
  done = true;
  // One line per command file; keep them in the order `help` lists them.
  registerInfoCommand();
  registerSyncCommand();
  registerSynthCommand();
  registerTrackCommand();
  registerMotEvalCommand();
  registerCalibrateIntrinsicsCommand();
  registerPnpCommand();
  registerApeCommand();
  registerRpeCommand();
  registerDetectCommand();
  registerBvh2SmplCommand();
  registerEvalCommand();
  registerExportCommand();
  registerSegmentCommand();
  registerFitCommand();
  registerFitsCommand();
  registerMapCommand();
  registerRegisterCommand();
  registerTrajcheckCommand();
  registerMakeLabelsCommand();
}

}  // namespace s4d::cli
