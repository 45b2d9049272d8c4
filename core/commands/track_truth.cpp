#include "core/commands/track_truth.h"

#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/track/join_hints.h"
#include "core/track/track_edits.h"

namespace s4d::cli {

std::vector<std::string> readTrackTruth(const std::filesystem::path& path) {
  const std::string text = readFileText(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw FormatError(path.string(), std::string("not JSON: ") + e.what());
  }
  if (!j.is_array()) throw FormatError(path.string(), "expected a list of detections");
  std::vector<std::string> truth;
  truth.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    if (!e.is_object() || !e.contains("truth") || !e["truth"].is_string()) {
      throw FormatError(path.string(), "[" + std::to_string(i) + "].truth: expected a string");
    }
    truth.push_back(e["truth"].get<std::string>());
  }
  return truth;
}

namespace {

// Truth IDs: performer 1, passer-by K -> 1000 + K, false positives dropped.
int truthId(const std::string& t) {
  if (t == "performer") return 1;
  if (t.rfind("passerby_", 0) == 0) {
    try {
      return 1000 + std::stoi(t.substr(9));
    } catch (const std::exception&) {
    }
  }
  return -1;
}

std::vector<Detection> truthSet(const std::vector<Detection>& tracked,
                                const std::vector<std::string>& truth, bool performerOnly) {
  std::vector<Detection> gt;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const int id = truthId(truth[i]);
    if (id < 0 || (performerOnly && id != 1)) continue;
    gt.push_back(tracked[i]);
    gt.back().trackId = id;
  }
  return gt;
}

// Tracked boxes; with `onlyTruth`, just those whose truth is that label.
std::vector<Detection> trackedOnly(const std::vector<Detection>& tracked,
                                   const std::vector<std::string>& truth,
                                   const char* onlyTruth = nullptr) {
  std::vector<Detection> out;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    if (tracked[i].trackId >= 0 && (!onlyTruth || truth[i] == onlyTruth)) out.push_back(tracked[i]);
  }
  return out;
}

// Track ID -> is it mostly the performer's boxes.
std::map<int, bool> performerTracks(const std::vector<Detection>& tracked,
                                    const std::vector<std::string>& truth) {
  std::map<int, std::pair<int, int>> votes;  // performer boxes, all boxes
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    if (tracked[i].trackId < 0) continue;
    auto& v = votes[tracked[i].trackId];
    v.first += truth[i] == "performer";
    ++v.second;
  }
  std::map<int, bool> out;
  for (const auto& [id, v] : votes) out[id] = 2 * v.first > v.second;
  return out;
}

}  // namespace

TrackTruthReport scoreAgainstTruth(const std::vector<Detection>& tracked,
                                   const std::vector<std::string>& truth,
                                   const std::string& truthFile) {
  if (truth.size() != tracked.size()) {
    throw FormatError(truthFile, std::to_string(truth.size()) + " entries for " +
                                     std::to_string(tracked.size()) + " detections");
  }
  TrackTruthReport r;
  const std::vector<Detection> gtAll = truthSet(tracked, truth, false);
  const std::vector<Detection> gtPerformer = truthSet(tracked, truth, true);
  r.all = eval::evaluateMot(gtAll, trackedOnly(tracked, truth));
  // The IDs the performer's boxes got: other people's tracks are not the performer's FPs.
  r.performer = eval::evaluateMot(gtPerformer, trackedOnly(tracked, truth, "performer"));
  for (const auto& [id, isPerformer] : performerTracks(tracked, truth))
    r.performerTracks += isPerformer;

  // Oracle review: accept the best correct join hint, re-rank, until no switch is left.
  std::vector<Detection> edited = tracked;  // same order as truth: merges keep positions
  int switches = r.performer.switches;
  std::set<std::pair<int, int>> wrong;  // each wrong hint counted once
  while (switches > 0) {
    const std::map<int, bool> isPerformer = performerTracks(edited, truth);
    bool accepted = false;
    for (const track::JoinHint& h : track::suggestJoins(edited)) {
      if (!isPerformer.at(h.endingId) || !isPerformer.at(h.startingId)) {
        wrong.insert({h.endingId, h.startingId});
        continue;
      }
      track::TrackEditResult m = track::mergeTracks(edited, h.endingId, h.startingId);
      if (!m.applied) continue;
      edited = std::move(m.tracks);
      ++r.joinsAccepted;
      accepted = true;
      break;
    }
    if (!accepted) break;
    switches = eval::evaluateMot(gtPerformer, trackedOnly(edited, truth, "performer")).switches;
  }
  r.wrongHintsSkipped = int(wrong.size());
  r.performerSwitchesLeft = switches;
  return r;
}

}  // namespace s4d::cli
