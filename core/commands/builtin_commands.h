#pragma once
// The register function of each built-in command (one per cmd_*.cpp file).

namespace s4d::cli {

void registerInfoCommand();
void registerSyncCommand();
void registerSynthCommand();
void registerTrackCommand();
void registerMotEvalCommand();
void registerCalibrateIntrinsicsCommand();
void registerPnpCommand();
void registerApeCommand();
void registerRpeCommand();
void registerDetectCommand();
void registerBvh2SmplCommand();
void registerEvalCommand();
void registerExportCommand();
void registerSegmentCommand();
void registerFitCommand();
void registerFitsCommand();
void registerMapCommand();
void registerRegisterCommand();
void registerTrajcheckCommand();
void registerMakeLabelsCommand();

}  // namespace s4d::cli
