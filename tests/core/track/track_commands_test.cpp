// Track edits as undoable project commands: each edit, its undo and redo, refusals that
// change nothing, persistence of the edits and of their history across reopening.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/track/project_tracks.h"
#include "core/track/track_commands.h"
#include "core/track/track_set.h"
#include "test_support.h"

namespace s4d::track {
namespace {
namespace kinds = annotation_kinds;

Detection box(int frame, int id, double cx, double cy = 500, double h = 200) {
  Detection d;
  d.frame = frame;
  d.trackId = id;
  d.box = {cx - h / 4, cy - h / 2, cx + h / 4, cy + h / 2};
  d.score = 0.75;
  return d;
}

// Track 1 on frames 0-9 (with a skeleton), track 2 on frames 5-14, track 3 on frames 20-24.
std::vector<Detection> sample() {
  std::vector<Detection> t;
  for (int f = 0; f < 10; ++f) {
    t.push_back(box(f, 1, 100 + f));
    t.back().hasKeypoints = true;
    for (int k = 0; k < kCocoJointCount; ++k)
      t.back().keypoints[k] = {100.0 + f + k, 450.0 + k, 0.9};
  }
  for (int f = 5; f < 15; ++f) t.push_back(box(f, 2, 800));
  for (int f = 20; f < 25; ++f) t.push_back(box(f, 3, 300));
  return t;
}

// Every stored item of a kind, as "track/frame=value" lines: the project state to compare.
std::vector<std::string> dump(ProjectStore& store, const char* kind) {
  std::vector<std::string> lines;
  for (const auto track : store.tracks(kind))
    for (const auto& item : store.trackItems(kind, track))
      lines.push_back(std::to_string(track) + "/" + std::to_string(item.frame) + "=" + item.value);
  return lines;
}

int boxCount(const ProjectTracks& t, int id) {
  return int(boxesOfTrack(t.boxes, id).size());
}

class TrackCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    store = std::make_unique<ProjectStore>(dir / "p.s4dproj");
    undo = std::make_unique<UndoStack>(*store);
    TrackCommand import = importTracksCommand(loadProjectTracks(*store), sample());
    ASSERT_TRUE(import.ok()) << import.explanation;
    ASSERT_TRUE(pushTrackCommand(*undo, import));
    imported = dump(*store, kinds::kTrackBox);
  }
  ProjectTracks tracks() { return loadProjectTracks(*store); }
  void push(TrackCommand c) {
    ASSERT_TRUE(c.ok()) << c.explanation;
    pushTrackCommand(*undo, c);
  }
  // Undo restores the state before the edit and redo the state after it.
  void expectUndoRedo(const std::vector<std::string>& before) {
    const auto after = dump(*store, kinds::kTrackBox);
    ASSERT_TRUE(undo->undo());
    EXPECT_EQ(dump(*store, kinds::kTrackBox), before);
    ASSERT_TRUE(undo->redo());
    EXPECT_EQ(dump(*store, kinds::kTrackBox), after);
  }

  test::TempDir dir{"trackcmd"};
  std::unique_ptr<ProjectStore> store;
  std::unique_ptr<UndoStack> undo;
  std::vector<std::string> imported;
};

TEST_F(TrackCommands, ImportStoresEveryTrackedBoxWithItsSkeletonAsOneStep) {
  EXPECT_EQ(undo->count(), 1u);
  const ProjectTracks t = tracks();
  ASSERT_EQ(t.boxes.size(), 25u);
  EXPECT_EQ(boxCount(t, 1), 10);
  const Detection& first = t.boxes[0];
  EXPECT_EQ(first.trackId, 1);
  EXPECT_DOUBLE_EQ(first.box.x1, 50);
  EXPECT_DOUBLE_EQ(first.box.y2, 600);
  EXPECT_DOUBLE_EQ(first.score, 0.75);
  ASSERT_TRUE(first.hasKeypoints);
  EXPECT_DOUBLE_EQ(first.keypoints[16].x, 116);
  const auto j = nlohmann::json::parse(*store->getFrameItem(kinds::kTrackBox, 2, 5));
  EXPECT_EQ(j["source"], "detector");
  ASSERT_TRUE(undo->undo());
  EXPECT_TRUE(dump(*store, kinds::kTrackBox).empty());
}

TEST_F(TrackCommands, ImportGivesDuplicatesFreshIdsAndLeavesUntrackedOut) {
  std::vector<Detection> dets = {box(0, 4, 10), box(0, 4, 300), box(1, -1, 50)};
  TrackCommand c = importTracksCommand(tracks(), dets);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(c.explanation.find("1 duplicate"), std::string::npos) << c.explanation;
  push(std::move(c));
  const ProjectTracks t = tracks();
  ASSERT_EQ(t.boxes.size(), 2u);  // the sample's boxes were replaced
  EXPECT_EQ(t.boxes[0].trackId, 4);
  EXPECT_EQ(t.boxes[1].trackId, 5);
  EXPECT_DOUBLE_EQ(t.boxes[1].box.x1, 250);
}

TEST_F(TrackCommands, MergeMovesOnlyTheOtherTracksBoxesAndUndoes) {
  push(mergeTracksCommand(tracks(), 1, 3));
  const ProjectTracks t = tracks();
  EXPECT_EQ(boxCount(t, 1), 15);
  EXPECT_EQ(boxCount(t, 3), 0);
  // 5 deletes + 5 puts: only the affected boxes are stored in the command.
  const auto history = nlohmann::json::parse(undo->command(1).toJson());
  EXPECT_EQ(history["children"].size(), 10u) << history.dump().substr(0, 300);
  // The moved box keeps its stored JSON (source "detector").
  EXPECT_EQ(nlohmann::json::parse(*store->getFrameItem(kinds::kTrackBox, 1, 22))["source"],
            "detector");
  expectUndoRedo(imported);
}

TEST_F(TrackCommands, MergeOfOverlappingTracksIsRefusedWithTheFrames) {
  const TrackCommand c = mergeTracksCommand(tracks(), 1, 2);
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.explanation.find("5-9"), std::string::npos) << c.explanation;
  EXPECT_EQ(undo->count(), 1u);
  EXPECT_EQ(dump(*store, kinds::kTrackBox), imported);
}

TEST_F(TrackCommands, AcceptingAJoinMergesAndThePerformerMarkFollows) {
  push(setPerformerCommand(tracks(), 3));
  JoinHint hint;
  hint.endingId = 1;
  hint.startingId = 3;
  push(acceptJoinCommand(tracks(), hint));
  EXPECT_EQ(tracks().performer, 1);
  EXPECT_EQ(boxCount(tracks(), 1), 15);
  ASSERT_TRUE(undo->undo());
  EXPECT_EQ(tracks().performer, 3);
  EXPECT_EQ(boxCount(tracks(), 3), 5);
}

TEST_F(TrackCommands, SplitAtThePlayheadMakesANewTrack) {
  push(splitTrackCommand(tracks(), 2, 10));
  const ProjectTracks t = tracks();
  EXPECT_EQ(boxCount(t, 2), 5);
  EXPECT_EQ(boxCount(t, 4), 5);  // the next free ID
  EXPECT_EQ(t.boxes[boxesOfTrack(t.boxes, 4)[0]].frame, 10);
  expectUndoRedo(imported);
  EXPECT_FALSE(splitTrackCommand(tracks(), 2, 5).ok());  // one side would be empty
}

TEST_F(TrackCommands, ReassignFromAFrameOnAndForOneFrame) {
  push(reassignTrackCommand(tracks(), 1, 9, 7, ReassignScope::kFromFrameOn));
  EXPECT_EQ(boxCount(tracks(), 9), 3);
  expectUndoRedo(imported);
  const auto before = dump(*store, kinds::kTrackBox);
  push(reassignTrackCommand(tracks(), 3, 8, 22, ReassignScope::kOneFrame));
  EXPECT_EQ(boxCount(tracks(), 8), 1);
  expectUndoRedo(before);
  // Refused: track 2 already has a box on frames 7-9.
  const TrackCommand clash = reassignTrackCommand(tracks(), 9, 2, 7, ReassignScope::kFromFrameOn);
  EXPECT_FALSE(clash.ok());
  EXPECT_FALSE(clash.explanation.empty());
}

TEST_F(TrackCommands, DeleteARangeAndAWholePerformerTrack) {
  push(deleteTrackCommand(tracks(), 2, 6, 8));
  EXPECT_EQ(boxCount(tracks(), 2), 7);
  expectUndoRedo(imported);
  push(setPerformerCommand(tracks(), 3));
  push(deleteTrackCommand(tracks(), 3));
  EXPECT_EQ(boxCount(tracks(), 3), 0);
  EXPECT_FALSE(tracks().performer);
  ASSERT_TRUE(undo->undo());
  EXPECT_EQ(tracks().performer, 3);
  EXPECT_FALSE(deleteTrackCommand(tracks(), 42).ok());
}

TEST_F(TrackCommands, InterpolateFillsTheGapLinearly) {
  // Make a gap: delete frames 2-6 of track 1, then interpolate between frames 1 and 7.
  push(deleteTrackCommand(tracks(), 1, 2, 6));
  push(interpolateTrackCommand(tracks(), 1));
  const ProjectTracks t = tracks();
  EXPECT_EQ(boxCount(t, 1), 10);
  for (const int i : boxesOfTrack(t.boxes, 1)) {
    const Detection& d = t.boxes[i];
    EXPECT_NEAR((d.box.x1 + d.box.x2) / 2, 100 + d.frame, 1e-9) << "frame " << d.frame;
  }
  EXPECT_EQ(nlohmann::json::parse(*store->getFrameItem(kinds::kTrackBox, 1, 4))["source"],
            "interpolated");
  EXPECT_FALSE(interpolateTrackCommand(tracks(), 1).ok());  // nothing left to fill
}

TEST_F(TrackCommands, AddAndAdjustABoxByHand) {
  push(setTrackBoxCommand(tracks(), 3, 30, {1, 2, 30, 80}));
  auto j = nlohmann::json::parse(*store->getFrameItem(kinds::kTrackBox, 3, 30));
  EXPECT_EQ(j["source"], "manual");
  EXPECT_EQ(j["box"], nlohmann::json({1, 2, 30, 80}));
  // Adjusting keeps the skeleton of the detected box.
  push(setTrackBoxCommand(tracks(), 1, 0, {40, 400, 160, 610}));
  j = nlohmann::json::parse(*store->getFrameItem(kinds::kTrackBox, 1, 0));
  EXPECT_EQ(j["source"], "manual");
  EXPECT_DOUBLE_EQ(j["conf"].get<double>(), 1.0);
  EXPECT_EQ(j["keypoints"].size(), 17u);
  ASSERT_TRUE(undo->undo());
  EXPECT_EQ(nlohmann::json::parse(*store->getFrameItem(kinds::kTrackBox, 1, 0))["source"],
            "detector");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(setTrackBoxCommand(tracks(), 1, 0, {nan, 0, 10, 10}).ok());
  EXPECT_FALSE(setTrackBoxCommand(tracks(), 1, 0, {10, 0, 10, 10}).ok());
  EXPECT_FALSE(setTrackBoxCommand(tracks(), 1, -1, {0, 0, 10, 10}).ok());
  EXPECT_FALSE(setTrackBoxCommand(tracks(), -2, 0, {0, 0, 10, 10}).ok());
}

TEST_F(TrackCommands, MarkOutsideDeletesTheBoxesAndOccludedKeepsThem) {
  push(markTrackRangeCommand(tracks(), 2, 12, 16, TrackFrameState::kOutside));
  ProjectTracks t = tracks();
  EXPECT_EQ(boxCount(t, 2), 7);  // frames 12-14 had boxes
  EXPECT_EQ(t.states.size(), 5u);
  EXPECT_EQ(t.states.at({2, 16}), TrackFrameState::kOutside);
  push(markTrackRangeCommand(tracks(), 1, 3, 4, TrackFrameState::kOccluded));
  t = tracks();
  EXPECT_EQ(boxCount(t, 1), 10);
  EXPECT_EQ(t.states.at({1, 3}), TrackFrameState::kOccluded);
  push(markTrackRangeCommand(tracks(), 1, 0, 9, TrackFrameState::kVisible));
  EXPECT_EQ(tracks().states.size(), 5u);
  ASSERT_TRUE(undo->undo());
  ASSERT_TRUE(undo->undo());
  ASSERT_TRUE(undo->undo());
  EXPECT_TRUE(tracks().states.empty());
  EXPECT_EQ(dump(*store, kinds::kTrackBox), imported);
  EXPECT_FALSE(markTrackRangeCommand(tracks(), 1, 5, 4, TrackFrameState::kOutside).ok());
  EXPECT_FALSE(markTrackRangeCommand(tracks(), 1, 0, 3, TrackFrameState::kVisible).ok());
}

TEST_F(TrackCommands, PerformerMarkRefusesUnknownTracksAndRepeats) {
  EXPECT_FALSE(setPerformerCommand(tracks(), 77).ok());
  push(setPerformerCommand(tracks(), 2));
  EXPECT_EQ(nlohmann::json::parse(*store->get(kinds::kPerformerTrack, "performer"))["track"], 2);
  EXPECT_FALSE(setPerformerCommand(tracks(), 2).ok());
  push(setPerformerCommand(tracks(), std::nullopt));
  EXPECT_FALSE(store->get(kinds::kPerformerTrack, "performer"));
}

TEST_F(TrackCommands, EditsAndTheirUndoHistorySurviveReopeningTheProject) {
  push(mergeTracksCommand(tracks(), 1, 3));
  push(setPerformerCommand(tracks(), 1));
  const auto merged = dump(*store, kinds::kTrackBox);
  undo.reset();
  store.reset();
  store = std::make_unique<ProjectStore>(dir / "p.s4dproj");
  undo = std::make_unique<UndoStack>(*store);
  EXPECT_EQ(dump(*store, kinds::kTrackBox), merged);
  EXPECT_EQ(tracks().performer, 1);
  ASSERT_EQ(undo->count(), 3u);
  ASSERT_TRUE(undo->undo());
  ASSERT_TRUE(undo->undo());
  EXPECT_EQ(dump(*store, kinds::kTrackBox), imported);
  EXPECT_FALSE(tracks().performer);
}

TEST_F(TrackCommands, UnreadableStoredItemsAreFormatErrorsNamingTheProject) {
  const std::string file = (dir / "p.s4dproj").string();
  for (const char* bad : {R"({"box":[1,2,3]})", R"({"box":[1,2,"x",4]})", R"([1,2,3,4])",
                          R"({"box":[1,2,3,4],"keypoints":[[1,2,3]]})"}) {
    store->putFrameItem(kinds::kTrackBox, 50, 1, bad);
    try {
      loadProjectTracks(*store);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_NE(e.problem().find("track 50 frame 1"), std::string::npos) << e.what();
    }
  }
  store->eraseFrameItem(kinds::kTrackBox, 50, 1);
  store->putFrameItem(kinds::kTrackState, 1, 1, R"({"state":"gone"})");
  EXPECT_THROW(loadProjectTracks(*store), FormatError);
  store->eraseFrameItem(kinds::kTrackState, 1, 1);
  store->put(kinds::kPerformerTrack, "performer", R"({"track":"a"})");
  EXPECT_THROW(loadProjectTracks(*store), FormatError);
}

TEST(TrackSetCommand, RefusesTwoBoxesOfOneTrackOnOneFrameAndNoChange) {
  test::TempDir dir("trackset");
  ProjectStore store(dir / "p.s4dproj");
  const ProjectTracks empty = loadProjectTracks(store);
  EXPECT_FALSE(trackSetCommand(empty, {box(3, 1, 10), box(3, 1, 90)}, "x").ok());
  EXPECT_FALSE(trackSetCommand(empty, {}, "x").ok());
  EXPECT_FALSE(importTracksCommand(empty, {box(0, -1, 10)}).ok());
  const auto byFrame = boxesByFrame(sample(), 30);
  ASSERT_EQ(byFrame.size(), 30u);
  EXPECT_EQ(byFrame[7].size(), 2u);
  EXPECT_TRUE(byFrame[17].empty());
}

}  // namespace
}  // namespace s4d::track
