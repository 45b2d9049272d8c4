#pragma once
// The register function of each built-in command (one per cmd_*.cpp file).

namespace s4d::cli {

void registerInfoCommand();
void registerSyncCommand();
void registerSynthCommand();
void registerCalibrateIntrinsicsCommand();
void registerPnpCommand();

}  // namespace s4d::cli
