#pragma once
// Headless commands over plugins (registered into the core's command registry from the
// app, since loading plugins needs Qt):
//   plugins [--json]                                  loaded and refused plugins, reasons
//   import NAME INPUT --seq SEQ [--out FILE] [--force] a plugin's detection or motion importer
//   export-with NAME SEQ --out DIR                    a plugin's exporter

namespace s4d::app {

void registerPluginCommands();

}  // namespace s4d::app
