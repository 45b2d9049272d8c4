#include "core/fit/fit_point_edits.h"

#include <unordered_map>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/sequence/sequence.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::fit {
namespace {

using nlohmann::json;

struct ParsedEdit {
  std::vector<std::int64_t> removed;
  std::vector<Eigen::Vector3d> added;
  bool invalid = false;
};

ParsedEdit parseEdit(const HumanPointEdit& e, const std::string& where) {
  const std::string at = "human.points frame " + std::to_string(e.frameId) + ": ";
  const json j = json::parse(e.json, nullptr, false);
  if (j.is_discarded()) throw FormatError(where, at + "not valid JSON");
  if (!j.is_object()) throw FormatError(where, at + "not a JSON object");
  ParsedEdit p;
  if (const auto r = j.find("removed"); r != j.end()) {
    if (!r->is_array()) throw FormatError(where, at + "removed is not an array");
    for (const auto& v : *r) {
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
        throw FormatError(where, at + "removed holds something that is not a point index");
      p.removed.push_back(v.get<std::int64_t>());
    }
  }
  if (const auto a = j.find("added"); a != j.end()) {
    if (!a->is_array()) throw FormatError(where, at + "added is not an array");
    for (const auto& q : *a) {
      if (!q.is_array() || q.size() != 3 || !q[0].is_number() || !q[1].is_number() ||
          !q[2].is_number())
        throw FormatError(where, at + "added holds an entry that is not [x, y, z]");
      const Eigen::Vector3d v(q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
      if (!v.allFinite()) throw FormatError(where, at + "added holds a non-finite point");
      p.added.push_back(v);
    }
  }
  if (const auto v = j.find("invalid"); v != j.end()) {
    if (!v->is_boolean()) throw FormatError(where, at + "invalid is not a boolean");
    p.invalid = v->get<bool>();
  }
  return p;
}

// Drops the points within `tol` of any removed PCD point; returns how many went.
std::size_t removePoints(std::vector<Eigen::Vector3d>& points, const PointCloud& cloud,
                         const std::vector<std::int64_t>& removed, double tol,
                         const std::string& where, std::int64_t frameId) {
  // Hash grid of cell `tol` over the removed points: each label point checks 27 cells.
  const auto cell = [tol](const Eigen::Vector3d& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / tol)),
                           static_cast<int>(std::floor(p.y() / tol)),
                           static_cast<int>(std::floor(p.z() / tol)));
  };
  const auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x())) * 73856093u) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y())) * 19349663u) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z())) * 83492791u);
  };
  std::unordered_multimap<std::uint64_t, Eigen::Vector3d> grid;
  grid.reserve(removed.size());
  for (const std::int64_t k : removed) {
    if (static_cast<std::size_t>(k) >= cloud.size())
      throw FormatError(where, "human.points frame " + std::to_string(frameId) +
                                   ": removed point " + std::to_string(k) + " outside its " +
                                   std::to_string(cloud.size()) + " PCD points");
    const Eigen::Vector3d q = cloud.xyz[static_cast<std::size_t>(k)].cast<double>();
    if (q.allFinite()) grid.emplace(key(cell(q)), q);
  }
  const double tol2 = tol * tol;
  const auto isRemoved = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3i c = cell(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto [b, e] = grid.equal_range(key(c + Eigen::Vector3i(dx, dy, dz)));
          for (auto it = b; it != e; ++it)
            if ((it->second - p).squaredNorm() <= tol2) return true;
        }
    return false;
  };
  const std::size_t before = points.size();
  std::erase_if(points, isRemoved);
  return before - points.size();
}

}  // namespace

PointEditStats applyHumanPointEdits(FitInput& input, const std::vector<HumanPointEdit>& edits,
                                    const LidarFrameLoader& lidarFrame, const std::string& where,
                                    const PointEditOptions& options) {
  if (!(options.matchTolerance > 0))
    throw InvalidArgument("point edits: matchTolerance must be > 0");
  std::unordered_map<std::int64_t, std::size_t> rowOfId;
  for (std::size_t i = 0; i < input.frameIds.size(); ++i) rowOfId[input.frameIds[i]] = i;
  PointEditStats stats;
  for (const HumanPointEdit& e : edits) {
    const ParsedEdit p = parseEdit(e, where);
    const auto row = rowOfId.find(e.frameId);
    if (row == rowOfId.end()) continue;  // a frame without labels: nothing fitted there
    auto& points = input.frames[row->second].humanPoints;
    ++stats.framesEdited;
    if (p.invalid) {
      ++stats.framesInvalid;
      stats.pointsRemoved += points.size();
      points.clear();
      continue;
    }
    if (!p.removed.empty()) {
      if (!lidarFrame)
        throw InvalidArgument("point edits: removed points need a LiDAR frame loader");
      const auto cloud = lidarFrame(e.frameId);
      if (!cloud) throw FormatError(where, "no LiDAR frame " + std::to_string(e.frameId));
      stats.pointsRemoved +=
          removePoints(points, *cloud, p.removed, options.matchTolerance, where, e.frameId);
    }
    points.insert(points.end(), p.added.begin(), p.added.end());
    stats.pointsAdded += p.added.size();
  }
  return stats;
}

LidarFrameLoader sequenceLidarFrameLoader(const std::filesystem::path& sequenceDir) {
  auto sequence = std::make_shared<std::shared_ptr<Sequence>>();
  return [sequence, sequenceDir](std::int64_t frameId) -> std::shared_ptr<const PointCloud> {
    if (!*sequence) {
      SequenceOpenOptions o;
      o.summarizeStreams = false;
      o.frameCacheBytes = std::size_t(64) << 20;  // edits touch few frames
      *sequence = Sequence::open(sequenceDir, o);
      const SequenceLayout& layout = (*sequence)->layout();
      if (layout.lidarFramesDir.empty() || !std::filesystem::is_directory(layout.lidarFramesDir))
        throw FormatError(sequenceDir.string(), "no LiDAR frame folder for the point edits");
    }
    if (frameId < 0 || static_cast<std::size_t>(frameId) >= (*sequence)->lidarFrameCount())
      throw FormatError(sequenceDir.string(),
                        "point edit of frame " + std::to_string(frameId) + ", not a LiDAR frame");
    return (*sequence)->lidarFrame(static_cast<std::size_t>(frameId));  // a gap: FormatError
  };
}

}  // namespace s4d::fit
