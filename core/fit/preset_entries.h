#pragma once
// The key/value entries of a fit preset file before they become FitOptions, so the JSON and
// the YAML readers share one validation (fit_options.cpp): unknown keys, values that are
// not numbers, non-integers for integer fields and check() failures all name the file.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/fit/fit_options.h"

namespace s4d::fit {

struct PresetEntry {
  std::string key;
  std::optional<double> number;  // nullopt: the value is not a number
};

// Reads a YAML preset: a mapping of scalar values (yaml-cpp, confined to its .cpp). Throws
// FormatError naming the file for a missing file, bad YAML or a root that is not a mapping.
std::vector<PresetEntry> readYamlPresetEntries(const std::filesystem::path& path);

// `base` with the entries applied; throws FormatError naming `file` and the key.
FitOptions applyPresetEntries(const std::string& file, const std::vector<PresetEntry>& entries,
                              const FitOptions& base);

}  // namespace s4d::fit
