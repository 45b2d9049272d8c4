#include "core/eval/mot_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_set>

#include "core/base/error.h"
#include "core/formats/mot_text.h"
#include "core/track/assignment.h"
#include "core/track/box_similarity.h"

namespace s4d::eval {
namespace {

std::uint64_t pairKey(int o, int h) {
  return (std::uint64_t(std::uint32_t(o)) << 32) | std::uint32_t(h);
}

void requireUnique(std::span<const int> ids, const char* what) {
  std::unordered_set<int> seen;
  for (int id : ids) {
    if (!seen.insert(id).second) {
      throw InvalidArgument(std::string(what) + " id " + std::to_string(id) +
                            " appears twice in one frame");
    }
  }
}

double ratio(double num, double den) {
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void MotAccumulator::update(std::span<const int> oids, std::span<const int> hids,
                            std::span<const double> dist) {
  const int no = int(oids.size()), nh = int(hids.size());
  if (dist.size() != std::size_t(no) * nh && !(dist.empty() && (no == 0 || nh == 0))) {
    throw InvalidArgument("MotAccumulator: " + std::to_string(dist.size()) + " distances for " +
                          std::to_string(no) + " objects x " + std::to_string(nh) + " hypotheses");
  }
  requireUnique(oids, "object");
  requireUnique(hids, "hypothesis");
  ++counts_.frames;
  counts_.numObjects += no;
  counts_.numPredictions += nh;
  auto d = [&](int i, int j) { return dist[std::size_t(i) * nh + j]; };

  hypOfObject_.assign(no, -1);
  objectOfHyp_.assign(nh, -1);
  for (int j = 0; j < nh; ++j) ++hypothesisFrames_[hids[j]];
  for (int i = 0; i < no; ++i) {
    for (int j = 0; j < nh; ++j) {
      if (std::isfinite(d(i, j))) ++cooccurrences_[pairKey(oids[i], hids[j])];
    }
  }

  // 1. Keep last matches still present and valid.
  for (int i = 0; i < no; ++i) {
    const auto it = objects_.find(oids[i]);
    if (it == objects_.end() || !it->second.hasLastHypothesis) continue;
    for (int j = 0; j < nh; ++j) {
      if (hids[j] != it->second.lastHypothesis || objectOfHyp_[j] >= 0) continue;
      if (std::isfinite(d(i, j))) {
        hypOfObject_[i] = j;
        objectOfHyp_[j] = i;
        ++counts_.matches;
        distanceSum_ += d(i, j);
      }
      break;
    }
  }
  // 2. Min-cost assignment of the rest.
  scratch_.assign(std::size_t(no) * nh, track::kForbidden);
  for (int i = 0; i < no; ++i) {
    if (hypOfObject_[i] >= 0) continue;
    for (int j = 0; j < nh; ++j) {
      if (objectOfHyp_[j] < 0 && std::isfinite(d(i, j)))
        scratch_[std::size_t(i) * nh + j] = d(i, j);
    }
  }
  const std::vector<int> assigned = track::solveAssignment(scratch_, no, nh);
  for (int i = 0; i < no; ++i) {
    const int j = assigned[i];
    if (j < 0 || hypOfObject_[i] >= 0) continue;
    ObjectState& o = objects_[oids[i]];
    if (o.hasLastHypothesis && o.lastHypothesis != hids[j]) {
      ++counts_.switches;
    } else {
      ++counts_.matches;
    }
    distanceSum_ += d(i, j);
    hypOfObject_[i] = j;
    objectOfHyp_[j] = i;
  }
  // 3. Per-object bookkeeping: misses, tracked ratio, fragmentation.
  for (int i = 0; i < no; ++i) {
    ObjectState& o = objects_[oids[i]];
    ++o.frames;
    const bool tracked = hypOfObject_[i] >= 0;
    if (tracked) {
      ++o.tracked;
      if (o.missAfterTrack) ++counts_.fragmentations;
      o.missAfterTrack = false;
      o.everTracked = true;
      o.lastHypothesis = hids[hypOfObject_[i]];
      o.hasLastHypothesis = true;
    } else {
      ++counts_.misses;
      if (o.lastTracked) o.missAfterTrack = true;
    }
    o.lastTracked = tracked;
  }
  for (int j = 0; j < nh; ++j) {
    if (objectOfHyp_[j] < 0) ++counts_.falsePositives;
  }
}

MotMetrics MotAccumulator::metrics() const {
  MotMetrics m = counts_;
  m.numUniqueObjects = int(objects_.size());
  for (const auto& [id, o] : objects_) {
    const double r = double(o.tracked) / o.frames;
    if (r >= 0.8) {
      ++m.mostlyTracked;
    } else if (r < 0.2) {
      ++m.mostlyLost;
    } else {
      ++m.partiallyTracked;
    }
  }
  // Global ID matching: the one-to-one object/hypothesis map with the most co-occurrences.
  std::vector<int> oids, hids;
  for (const auto& [id, o] : objects_) oids.push_back(id);
  for (const auto& [id, n] : hypothesisFrames_) hids.push_back(id);
  std::sort(oids.begin(), oids.end());
  std::sort(hids.begin(), hids.end());
  std::unordered_map<int, int> colOfHyp;
  for (std::size_t j = 0; j < hids.size(); ++j) colOfHyp[hids[j]] = int(j);
  std::unordered_map<int, int> rowOfObj;
  for (std::size_t i = 0; i < oids.size(); ++i) rowOfObj[oids[i]] = int(i);
  const int no = int(oids.size()), nh = int(hids.size());
  std::vector<double> cost(std::size_t(no) * nh, 0.0);
  for (const auto& [key, n] : cooccurrences_) {
    const int o = int(std::uint32_t(key >> 32)), h = int(std::uint32_t(key));
    cost[std::size_t(rowOfObj.at(o)) * nh + colOfHyp.at(h)] = -double(n);
  }
  const std::vector<int> assigned = track::solveAssignment(cost, no, nh);
  double idtp = 0;
  for (int i = 0; i < no; ++i) {
    if (assigned[i] >= 0) idtp -= cost[std::size_t(i) * nh + assigned[i]];
  }
  m.idtp = int(std::lround(idtp));
  m.idfn = m.numObjects - m.idtp;
  m.idfp = m.numPredictions - m.idtp;

  const int det = m.detections();
  m.mota = m.numObjects > 0 ? 1.0 - double(m.misses + m.switches + m.falsePositives) / m.numObjects
                            : std::numeric_limits<double>::quiet_NaN();
  m.motp = ratio(distanceSum_, det);
  m.recall = ratio(det, m.numObjects);
  m.precision = ratio(det, det + m.falsePositives);
  m.idp = ratio(m.idtp, m.idtp + m.idfp);
  m.idr = ratio(m.idtp, m.idtp + m.idfn);
  m.idf1 = ratio(2.0 * m.idtp, m.numObjects + m.numPredictions);
  return m;
}

void MotEvalOptions::check() const {
  if (!(iouThreshold > 0 && iouThreshold <= 1)) {
    throw InvalidArgument("MotEvalOptions: iouThreshold must be in (0, 1], got " +
                          std::to_string(iouThreshold));
  }
}

MotMetrics evaluateMot(std::span<const Detection> gt, std::span<const Detection> tracks,
                       const MotEvalOptions& options) {
  options.check();
  // Frame -> indices, both sides; std::map keeps frames in order.
  std::map<int, std::pair<std::vector<int>, std::vector<int>>> frames;
  for (std::size_t i = 0; i < gt.size(); ++i) frames[gt[i].frame].first.push_back(int(i));
  for (std::size_t i = 0; i < tracks.size(); ++i) frames[tracks[i].frame].second.push_back(int(i));
  const double maxDistance = 1.0 - options.iouThreshold;
  MotAccumulator acc;
  std::vector<int> oids, hids;
  std::vector<double> dist;
  for (const auto& [frame, sides] : frames) {
    oids.clear();
    hids.clear();
    for (int i : sides.first) oids.push_back(gt[i].trackId);
    for (int j : sides.second) hids.push_back(tracks[j].trackId);
    dist.assign(oids.size() * hids.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t a = 0; a < oids.size(); ++a) {
      for (std::size_t b = 0; b < hids.size(); ++b) {
        const double dd = 1.0 - track::boxIou(gt[sides.first[a]].box, tracks[sides.second[b]].box);
        if (dd <= maxDistance + 1e-12) dist[a * hids.size() + b] = dd;
      }
    }
    try {
      acc.update(oids, hids, dist);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string(e.what()) + " (frame " + std::to_string(frame + 1) + ")");
    }
  }
  return acc.metrics();
}

namespace {

void requireUniquePerFrame(const std::vector<Detection>& dets, const std::filesystem::path& path) {
  std::unordered_set<std::uint64_t> seen;
  for (const Detection& d : dets) {
    if (!seen.insert(pairKey(d.frame, d.trackId)).second) {
      throw FormatError(path.string(), "id " + std::to_string(d.trackId) +
                                           " appears twice on frame " +
                                           std::to_string(d.frame + 1));
    }
  }
}

}  // namespace

MotMetrics evaluateMotFiles(const std::filesystem::path& groundTruth,
                            const std::filesystem::path& tracks, const MotEvalOptions& options) {
  options.check();
  const std::vector<Detection> gt = readMot(groundTruth);
  requireUniquePerFrame(gt, groundTruth);
  const std::vector<Detection> test = readMot(tracks);
  requireUniquePerFrame(test, tracks);
  return evaluateMot(gt, test, options);
}

}  // namespace s4d::eval
