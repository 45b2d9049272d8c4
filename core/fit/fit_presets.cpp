#include "core/fit/fit_presets.h"

#include "core/base/error.h"

namespace s4d::fit {

const std::vector<std::string>& builtinFitPresetNames() {
  static const std::vector<std::string> names = {"default", "fast", "accurate"};
  return names;
}

FitOptions builtinFitPreset(const std::string& name) {
  FitOptions o;
  if (name == "default") return o;
  if (name == "fast") {
    o.poseMode = 0;  // root only: no pose derivatives
    o.iterations = 8;
    o.outerRounds = 2;
    o.sampleResolution = 0.006;
    return o;
  }
  if (name == "accurate") {
    o.iterations = 25;
    o.outerRounds = 4;
    o.poseRounds = 2;
    o.sampleResolution = 0.003;
    return o;
  }
  throw InvalidArgument("no built-in fit preset \"" + name + "\" (default, fast, accurate)");
}

FitOptions resolveFitPreset(const std::string& nameOrFile) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(nameOrFile, ec)) return readFitPreset(nameOrFile);
  for (const std::string& n : builtinFitPresetNames())
    if (n == nameOrFile) return builtinFitPreset(n);
  throw FormatError(nameOrFile,
                    "no such preset file, nor a built-in preset (default, fast, "
                    "accurate)");
}

}  // namespace s4d::fit
