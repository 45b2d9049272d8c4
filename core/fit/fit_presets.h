#pragma once
// Built-in fit presets the studio's Fit dock and `fit --preset NAME` offer: "default" (the
// FitOptions defaults), "fast" (root only, fewer iterations: previews) and "accurate" (more
// iterations and rounds, denser mesh samples, the pose free in two rounds).

#include <filesystem>
#include <string>
#include <vector>

#include "core/fit/fit_options.h"

namespace s4d::fit {

// In the order a picker lists them.
const std::vector<std::string>& builtinFitPresetNames();
// Throws InvalidArgument for a name that is not built in.
FitOptions builtinFitPreset(const std::string& name);
// A preset file when `nameOrFile` is an existing file, else the built-in preset of that
// name. Throws FormatError naming it when it is neither (or the file is bad).
FitOptions resolveFitPreset(const std::string& nameOrFile);

}  // namespace s4d::fit
