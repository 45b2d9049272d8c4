#include "core/fit/fit_options.h"

#include <cctype>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/fit/preset_entries.h"

namespace s4d::fit {
namespace {

// One table of every field: its preset key and accessors, so read, write and check agree.
struct Field {
  const char* key;
  double* (*real)(FitOptions&);
  int* (*integer)(FitOptions&);
};

#define S4D_REAL(k, m)                             \
  Field {                                          \
    k, [](FitOptions& o) { return &o.m; }, nullptr \
  }
#define S4D_INT(k, m)                              \
  Field {                                          \
    k, nullptr, [](FitOptions& o) { return &o.m; } \
  }
const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      S4D_INT("segment_frames", segmentFrames),
      S4D_INT("overlap_frames", overlapFrames),
      S4D_REAL("w_trans", wTrans),
      S4D_REAL("w_orient", wOrient),
      S4D_REAL("w_joints", wJoints),
      S4D_REAL("w_contact", wContact),
      S4D_REAL("w_foot_slide", wFootSlide),
      S4D_REAL("w_prior", wPrior),
      S4D_REAL("w_prior_velocity", wPriorVelocity),
      S4D_REAL("prior_velocity_scale", priorVelocityScale),
      S4D_REAL("w_mesh_to_points", wMeshToPoints),
      S4D_REAL("w_boundary", wBoundary),
      S4D_REAL("w_pose_prior", wPosePrior),
      S4D_INT("pose_mode", poseMode),
      S4D_INT("pose_rounds", poseRounds),
      S4D_INT("init_from_points", initFromPoints),
      S4D_REAL("samples_to_points_share", samplesToPointsShare),
      S4D_REAL("robust_scale", robustScale),
      S4D_REAL("sample_resolution", sampleResolution),
      S4D_INT("min_human_points", minHumanPoints),
      S4D_REAL("max_correspondence", maxCorrespondence),
      S4D_REAL("stable_foot_speed", stableFootSpeed),
      S4D_INT("stable_foot_window", stableFootWindow),
      S4D_REAL("stable_foot_height", stableFootHeight),
      S4D_REAL("w_penetration", wPenetration),
      S4D_REAL("penetration_band", penetrationBand),
      S4D_REAL("contact_radius", contactRadius),
      S4D_INT("lift_sunk_feet", liftSunkFeet),
      S4D_INT("lift_half_window", liftHalfWindow),
      S4D_INT("iterations", iterations),
      S4D_INT("outer_rounds", outerRounds),
      S4D_INT("threads", threads),
  };
  return table;
}
#undef S4D_REAL
#undef S4D_INT

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidArgument("fit options: " + what);
}

}  // namespace

void FitOptions::check() const {
  require(segmentFrames >= 3, "segment_frames must be at least 3");
  require(overlapFrames >= 0 && overlapFrames < segmentFrames,
          "overlap_frames must be in [0, segment_frames)");
  FitOptions copy = *this;
  for (const Field& f : fields()) {
    if (!f.real) continue;
    const double v = *f.real(copy);
    require(std::isfinite(v) && v >= 0, std::string(f.key) + " must be finite and >= 0");
  }
  require(robustScale > 0, "robust_scale must be > 0");
  require(sampleResolution > 1e-4 && sampleResolution < 0.2,
          "sample_resolution must be in (1e-4, 0.2) radians");
  require(maxCorrespondence > 0, "max_correspondence must be > 0");
  require(contactRadius > 0, "contact_radius must be > 0");
  require(minHumanPoints >= 1, "min_human_points must be >= 1");
  require(iterations >= 1 && iterations <= 10000, "iterations must be in [1, 10000]");
  require(outerRounds >= 1 && outerRounds <= 100, "outer_rounds must be in [1, 100]");
  require(poseMode >= 0 && poseMode <= 2, "pose_mode must be 0, 1 or 2");
  require(initFromPoints == 0 || initFromPoints == 1, "init_from_points must be 0 or 1");
  require(poseRounds >= 0 && poseRounds <= 100, "pose_rounds must be in [0, 100]");
  require(stableFootWindow >= 1 && stableFootWindow <= 20, "stable_foot_window must be in [1, 20]");
  require(liftSunkFeet == 0 || liftSunkFeet == 1, "lift_sunk_feet must be 0 or 1");
  require(liftHalfWindow >= 0 && liftHalfWindow <= 50, "lift_half_window must be in [0, 50]");
  require(threads >= 0 && threads <= 256, "threads must be in [0, 256]");
}

FitOptions applyPresetEntries(const std::string& file, const std::vector<PresetEntry>& entries,
                              const FitOptions& base) {
  FitOptions o = base;
  for (const PresetEntry& e : entries) {
    const Field* field = nullptr;
    for (const Field& f : fields())
      if (e.key == f.key) field = &f;
    if (!field) throw FormatError(file, "unknown key \"" + e.key + "\"");
    if (!e.number) throw FormatError(file, "key \"" + e.key + "\" must be a number");
    const double v = *e.number;
    if (field->real) {
      *field->real(o) = v;
    } else {
      if (v != std::floor(v) || std::abs(v) > 1e9)
        throw FormatError(file, "key \"" + e.key + "\" must be an integer");
      *field->integer(o) = static_cast<int>(v);
    }
  }
  try {
    o.check();
  } catch (const InvalidArgument& e) {
    throw FormatError(file, e.what());
  }
  return o;
}

namespace {

std::vector<PresetEntry> readJsonPresetEntries(const std::filesystem::path& path) {
  const std::string file = path.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readFileText(path));
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw FormatError(file, "a fit preset must be a JSON object");
  std::vector<PresetEntry> entries;
  for (auto it = j.begin(); it != j.end(); ++it)
    entries.push_back(
        {it.key(), it->is_number() ? std::optional<double>(it->get<double>()) : std::nullopt});
  return entries;
}

}  // namespace

bool isYamlPresetPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".yaml" || ext == ".yml";
}

FitOptions readFitPreset(const std::filesystem::path& path, const FitOptions& base) {
  return applyPresetEntries(
      path.string(),
      isYamlPresetPath(path) ? readYamlPresetEntries(path) : readJsonPresetEntries(path), base);
}

std::string fitPresetJson(const FitOptions& options) {
  nlohmann::ordered_json j;
  FitOptions copy = options;
  for (const Field& f : fields()) {
    if (f.real)
      j[f.key] = *f.real(copy);
    else
      j[f.key] = *f.integer(copy);
  }
  return j.dump(2) + "\n";
}

std::string fitPresetYaml(const FitOptions& options) {
  // Every value through nlohmann's number formatting: the text reads back to the same
  // double (JSON numbers are valid YAML scalars).
  std::string out = "# SLOPER4D Studio fit preset\n";
  FitOptions copy = options;
  for (const Field& f : fields()) {
    const nlohmann::json v =
        f.real ? nlohmann::json(*f.real(copy)) : nlohmann::json(*f.integer(copy));
    out += std::string(f.key) + ": " + v.dump() + "\n";
  }
  return out;
}

void writeFitPreset(const std::filesystem::path& path, const FitOptions& options) {
  options.check();
  writeFileAtomic(path, isYamlPresetPath(path) ? fitPresetYaml(options) : fitPresetJson(options));
}

}  // namespace s4d::fit
