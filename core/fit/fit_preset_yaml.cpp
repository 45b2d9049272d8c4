#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/fit/preset_entries.h"

namespace s4d::fit {

std::vector<PresetEntry> readYamlPresetEntries(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::Load(readFileText(path));
  } catch (const YAML::Exception& e) {
    throw FormatError(file, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw FormatError(file, "a fit preset must be a YAML mapping");
  std::vector<PresetEntry> entries;
  for (const auto& item : root) {
    PresetEntry entry;
    try {
      entry.key = item.first.as<std::string>();
    } catch (const YAML::Exception&) {
      throw FormatError(file, "a key that is not a string");
    }
    if (item.second.IsScalar()) {
      double v = 0;
      // Plain numbers only: YAML's .inf/.nan and quoted strings are not numbers here.
      const bool quoted = item.second.Tag() == "!";
      if (!quoted && YAML::convert<double>::decode(item.second, v) && std::isfinite(v))
        entry.number = v;
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace s4d::fit
