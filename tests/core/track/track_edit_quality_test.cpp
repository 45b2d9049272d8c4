// Measured quality of the track editor on generated sequences (three seeds): the tracker alone
// (MOTA, IDF1, ID switches against ground_truth/tracks.json), then an annotator who imports
// the tracks into the project, marks the performer and accepts the join suggestions in rank
// order (rejecting the wrong ones: joins of another person), all as undoable project
// commands, until the performer has no ID switch left. Prints the figures.

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "core/base/file_util.h"
#include "core/eval/mot_metrics.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "core/track/join_hints.h"
#include "core/track/project_tracks.h"
#include "core/track/track_commands.h"
#include "core/track/tracker.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d {
namespace {

using BoxKey = std::tuple<int, double, double, double, double>;
BoxKey keyOf(const Detection& d) {
  return {d.frame, d.box.x1, d.box.y1, d.box.x2, d.box.y2};
}

struct Truth {
  std::map<BoxKey, std::string> byBox;  // who each detection is
  bool isPerformer(const Detection& d) const {
    const auto it = byBox.find(keyOf(d));
    return it != byBox.end() && it->second == "performer";
  }
};

// The performer's boxes as ground truth (ID 1) vs the IDs they carry in the project.
int performerSwitches(const track::ProjectTracks& t, const Truth& truth) {
  std::vector<Detection> gt, hyp;
  for (const Detection& d : t.boxes) {
    if (!truth.isPerformer(d)) continue;
    hyp.push_back(d);
    gt.push_back(d);
    gt.back().trackId = 1;
  }
  return eval::evaluateMot(gt, hyp).switches;
}

// Track ID -> are most of its boxes the performer's.
std::map<int, bool> performerTracks(const track::ProjectTracks& t, const Truth& truth) {
  std::map<int, std::pair<int, int>> votes;
  for (const Detection& d : t.boxes) {
    votes[d.trackId].first += truth.isPerformer(d);
    ++votes[d.trackId].second;
  }
  std::map<int, bool> out;
  for (const auto& [id, v] : votes) out[id] = 2 * v.first > v.second;
  return out;
}

// ground_truth/tracks.json: who each detection is, in the detection files' order.
std::vector<std::string> readTruthLabels(const std::filesystem::path& file) {
  std::vector<std::string> labels;
  for (const auto& e : nlohmann::json::parse(readFileText(file)))
    labels.push_back(e.at("truth").get<std::string>());
  return labels;
}

// Truth identities: performer 1, passer-by K 1000 + K, false positives none (-1).
int truthId(const std::string& label) {
  if (label == "performer") return 1;
  if (label.rfind("passerby_", 0) == 0) return 1000 + std::stoi(label.substr(9));
  return -1;
}

// The tracker's output against the true identities; `performerOnly` scores the performer's
// boxes and the IDs they got.
eval::MotMetrics scoreTracker(const std::vector<Detection>& tracked,
                              const std::vector<std::string>& labels, bool performerOnly) {
  std::vector<Detection> gt, hyp;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const int id = truthId(labels[i]);
    if (performerOnly && id != 1) continue;
    if (id >= 0) {
      gt.push_back(tracked[i]);
      gt.back().trackId = id;
    }
    if (tracked[i].trackId >= 0) hyp.push_back(tracked[i]);
  }
  return eval::evaluateMot(gt, hyp);
}

struct EditFigures {
  int performerSwitches = 0;  // before editing
  int edits = 0, joins = 0, rejected = 0, switchesLeft = 0;
};

// An annotator's session on `start` (tracked boxes) in a fresh project: import, mark the
// performer (the track holding most of the performer's boxes), then accept the join
// suggestions in rank order, rejecting those that join another person, until the performer
// has no ID switch left or no right suggestion remains. Every step is an undoable command;
// undoing the joins must give back the imported state.
EditFigures editToZeroSwitches(const std::vector<Detection>& start, const Truth& truth,
                               const std::filesystem::path& projectFile) {
  EditFigures f;
  ProjectStore store(projectFile);
  UndoStack undo(store);
  auto push = [&](track::TrackCommand c) {
    EXPECT_TRUE(c.ok()) << c.explanation;
    if (track::pushTrackCommand(undo, c)) ++f.edits;
  };
  push(track::importTracksCommand(track::loadProjectTracks(store), start));
  {
    const track::ProjectTracks t = track::loadProjectTracks(store);
    std::map<int, int> performerBoxes;
    for (const Detection& d : t.boxes) performerBoxes[d.trackId] += truth.isPerformer(d);
    int best = -1;
    for (const auto& [id, n] : performerBoxes)
      if (best < 0 || n > performerBoxes[best]) best = id;
    push(track::setPerformerCommand(t, best));
  }
  const std::size_t beforeJoins = undo.index();
  f.performerSwitches = performerSwitches(track::loadProjectTracks(store), truth);
  std::set<std::pair<int, int>> rejected;
  for (;;) {
    const track::ProjectTracks t = track::loadProjectTracks(store);
    f.switchesLeft = performerSwitches(t, truth);
    if (f.switchesLeft == 0) break;
    const auto isPerformer = performerTracks(t, truth);
    bool accepted = false;
    for (const track::JoinHint& h : track::suggestJoins(t.boxes)) {
      if (!isPerformer.at(h.endingId) || !isPerformer.at(h.startingId)) {
        rejected.insert({h.endingId, h.startingId});
        continue;
      }
      track::TrackCommand c = track::acceptJoinCommand(t, h);
      if (!c.ok()) continue;
      push(std::move(c));
      ++f.joins;
      accepted = true;
      break;
    }
    if (!accepted) break;
  }
  f.rejected = static_cast<int>(rejected.size());
  while (undo.index() > beforeJoins) undo.undo();
  EXPECT_EQ(performerSwitches(track::loadProjectTracks(store), truth), f.performerSwitches);
  return f;
}

std::string describe(const EditFigures& e) {
  return std::to_string(e.performerSwitches) + " performer switches -> " + std::to_string(e.edits) +
         " edits (import, performer mark, " + std::to_string(e.joins) + " joins accepted; " +
         std::to_string(e.rejected) + " wrong suggestions rejected), " +
         std::to_string(e.switchesLeft) + " switches left";
}

TEST(TrackEditQuality, JoinSuggestionsTakeThePerformerToZeroIdSwitches) {
  int fileSwitches = 0, fileJoins = 0;
  for (const std::uint64_t seed : {1, 2, 3}) {
    test::TempDir dir("trackquality");
    NullJobContext job;
    synth::SynthOptions o = synth::lightSynthOptions(12);
    o.seed = seed;
    test::generateCaptureCached(o, dir / "seq");
    const std::filesystem::path seq = dir / "seq";
    const std::vector<std::string> labels = readTruthLabels(seq / "ground_truth" / "tracks.json");
    // The COCO detections (the tracker's input) and the MOT file (a detector + tracker output
    // with injected identity switches) list the same detections in the same order.
    std::vector<Detection> dets;
    for (const CocoResult& r : readCocoResults(seq / (o.sequenceName + "_detections_coco.json"))) {
      dets.push_back(r.detection);
      dets.back().frame = static_cast<int>(r.imageId);
    }
    const std::vector<Detection> mot = readMot(seq / (o.sequenceName + "_tracks_mot.txt"));
    ASSERT_EQ(labels.size(), dets.size());
    ASSERT_EQ(labels.size(), mot.size());
    Truth cocoTruth, motTruth;
    for (std::size_t i = 0; i < dets.size(); ++i) {
      cocoTruth.byBox[keyOf(dets[i])] = labels[i];
      motTruth.byBox[keyOf(mot[i])] = labels[i];
    }

    const track::TrackerResult tracked = track::trackDetections(dets);
    const eval::MotMetrics all = scoreTracker(tracked.detections, labels, false);
    const eval::MotMetrics performer = scoreTracker(tracked.detections, labels, true);
    const eval::MotMetrics fileAll = scoreTracker(mot, labels, false);
    const EditFigures onTracker =
        editToZeroSwitches(tracked.detections, cocoTruth, dir / "tracker.s4dproj");
    const EditFigures onFile = editToZeroSwitches(mot, motTruth, dir / "file.s4dproj");
    std::cout << "seed " << seed << ": tracker MOTA " << all.mota << " IDF1 " << all.idf1
              << " ID switches " << all.switches << " (performer IDF1 " << performer.idf1 << ", "
              << performer.switches << " switches); editing it: " << describe(onTracker)
              << "\n         MOT file MOTA " << fileAll.mota << " IDF1 " << fileAll.idf1
              << " ID switches " << fileAll.switches << "; editing it: " << describe(onFile)
              << "\n";
    EXPECT_GT(all.mota, 0.9) << "seed " << seed;
    EXPECT_GT(all.idf1, 0.7) << "seed " << seed;
    EXPECT_EQ(onTracker.performerSwitches, performer.switches);
    EXPECT_EQ(onTracker.switchesLeft, 0) << "seed " << seed;
    EXPECT_EQ(onFile.switchesLeft, 0) << "seed " << seed;
    EXPECT_EQ(onFile.edits, 2 + onFile.joins);
    fileSwitches += onFile.performerSwitches;
    fileJoins += onFile.joins;
  }
  // The file's injected switches are there to be fixed, one accepted join each at most.
  EXPECT_GT(fileSwitches, 0);
  EXPECT_GT(fileJoins, 0);
  EXPECT_LE(fileJoins, fileSwitches);
}

}  // namespace
}  // namespace s4d
