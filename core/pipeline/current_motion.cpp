#include "core/pipeline/current_motion.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::pipeline {
namespace {

// Rows of `width` numbers from nested ([[...], ...]) or flat JSON arrays.
std::vector<double> numberRows(const nlohmann::json& v, std::size_t rows, std::size_t width,
                               const std::string& file, const std::string& what) {
  std::vector<double> out;
  out.reserve(rows * width);
  auto take = [&](const nlohmann::json& x) {
    if (!x.is_number()) throw FormatError(file, what + ": expected numbers");
    const double d = x.get<double>();
    if (!std::isfinite(d)) throw FormatError(file, what + ": NaN or infinite value");
    out.push_back(d);
  };
  if (!v.is_array()) throw FormatError(file, what + ": expected an array");
  for (const auto& row : v) {
    if (row.is_array()) {
      if (row.size() != width) {
        throw FormatError(file, what + ": rows of " + std::to_string(row.size()) +
                                    " values, expected " + std::to_string(width));
      }
      for (const auto& x : row) take(x);
    } else {
      take(row);
    }
  }
  if (out.size() != rows * width) {
    throw FormatError(file, what + ": " + std::to_string(out.size()) + " values, expected " +
                                std::to_string(rows) + " x " + std::to_string(width));
  }
  return out;
}

void applySegment(const std::string& id, const nlohmann::json& m, const std::string& file,
                  CurrentMotion& current) {
  const std::string what = std::string(annotation_kinds::kFitMotion) + " '" + id + "'";
  if (!m.is_object() || !m.contains("first") || !m.contains("last") ||
      !m["first"].is_number_integer() || !m["last"].is_number_integer()) {
    throw FormatError(file, what + ": expected integer 'first' and 'last'");
  }
  const auto first = m["first"].get<std::int64_t>(), last = m["last"].get<std::int64_t>();
  const auto frames = static_cast<std::int64_t>(current.motion.size());
  if (first < 0 || last < first || last >= frames) {
    throw FormatError(file, what + ": frames " + std::to_string(first) + ".." +
                                std::to_string(last) + " outside the " + std::to_string(frames) +
                                " label frames");
  }
  const auto n = static_cast<std::size_t>(last - first + 1);
  if (!m.contains("poses") || !m.contains("trans")) {
    throw FormatError(file, what + ": missing 'poses' or 'trans'");
  }
  const std::vector<double> poses = numberRows(m["poses"], n, 72, file, what + " poses");
  const std::vector<double> trans = numberRows(m["trans"], n, 3, file, what + " trans");
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t f = static_cast<std::size_t>(first) + i;
    std::copy_n(poses.begin() + 72 * i, 72, current.motion.poses[f].begin());
    current.motion.trans[f] = Eigen::Vector3d(trans[3 * i], trans[3 * i + 1], trans[3 * i + 2]);
    current.segmentOfFrame[f] = id;
  }
}

}  // namespace

std::size_t CurrentMotion::fittedFrames() const {
  std::size_t n = 0;
  for (const auto& s : segmentOfFrame) n += s.empty() ? 0 : 1;
  return n;
}

CurrentMotion currentMotion(const labels::Labels& labels, ProjectStore* store) {
  CurrentMotion current;
  current.motion = labels.secondPerson.motion;
  if (current.motion.poses.size() != current.motion.trans.size()) {
    throw InvalidArgument("labels: second_person pose has " +
                          std::to_string(current.motion.poses.size()) + " frames, mocap_trans " +
                          std::to_string(current.motion.trans.size()));
  }
  if (current.motion.framerate <= 0) current.motion.framerate = labels.framerate;
  current.segmentOfFrame.assign(current.motion.size(), {});
  if (!store) return current;
  const std::string file = store->file().string();
  for (const AnnotationEntry& r : store->list(annotation_kinds::kFitResult)) {
    const auto result = nlohmann::json::parse(r.value, nullptr, false);
    if (!result.is_object() || result.value("state", "") != "accepted") continue;
    const auto motionText = store->get(annotation_kinds::kFitMotion, r.key);
    if (!motionText) {
      throw FormatError(file, "fit segment '" + r.key + "' is accepted but has no " +
                                  annotation_kinds::kFitMotion);
    }
    const auto m = nlohmann::json::parse(*motionText, nullptr, false);
    applySegment(r.key, m, file, current);
    ++current.acceptedSegments;
  }
  return current;
}

}  // namespace s4d::pipeline
