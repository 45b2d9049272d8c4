#include "core/points/human_points_metrics.h"

#include <algorithm>
#include <unordered_map>

namespace s4d::points {
namespace {

double ratio(std::size_t num, std::size_t den) {
  return den ? double(num) / double(den) : 1.0;
}

double f1(const HumanPointsFrameScore& s) {
  const double d = 2.0 * s.truePositives + s.falsePositives + s.falseNegatives;
  return d > 0 ? 2.0 * s.truePositives / d : 1.0;
}

}  // namespace

HumanPointsScore scoreHumanPoints(const std::vector<HumanPointsFrame>& result,
                                  const std::vector<HumanPointsFrame>& truth,
                                  const HumanPointsScoreOptions& options) {
  std::unordered_map<std::int64_t, const HumanPointsFrame*> truthById;
  for (const auto& t : truth) truthById[t.frameId] = &t;
  HumanPointsScore score;
  for (const HumanPointsFrame& r : result) {
    const auto it = truthById.find(r.frameId);
    if (it == truthById.end()) continue;
    std::vector<std::uint32_t> found;
    if (r.valid || !options.invalidFramesAreEmpty) found = r.indices;
    std::vector<std::uint32_t> real = it->second->indices;
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    std::sort(real.begin(), real.end());
    real.erase(std::unique(real.begin(), real.end()), real.end());
    std::vector<std::uint32_t> common;
    std::set_intersection(found.begin(), found.end(), real.begin(), real.end(),
                          std::back_inserter(common));
    HumanPointsFrameScore s;
    s.frameId = r.frameId;
    s.truePositives = common.size();
    s.falsePositives = found.size() - common.size();
    s.falseNegatives = real.size() - common.size();
    s.precision = ratio(s.truePositives, found.size());
    s.recall = ratio(s.truePositives, real.size());
    score.truePositives += s.truePositives;
    score.falsePositives += s.falsePositives;
    score.falseNegatives += s.falseNegatives;
    score.perFrame.push_back(s);
  }
  score.frames = score.perFrame.size();
  score.precision = ratio(score.truePositives, score.truePositives + score.falsePositives);
  score.recall = ratio(score.truePositives, score.truePositives + score.falseNegatives);
  return score;
}

std::vector<HumanPointsFrameScore> worstFrames(const HumanPointsScore& score, std::size_t count) {
  std::vector<HumanPointsFrameScore> v = score.perFrame;
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    const double fa = f1(a), fb = f1(b);
    if (fa != fb) return fa < fb;
    return a.falsePositives + a.falseNegatives > b.falsePositives + b.falseNegatives;
  });
  if (v.size() > count) v.resize(count);
  return v;
}

}  // namespace s4d::points
