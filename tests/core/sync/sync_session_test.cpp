// The sync session over a real project store: peaks and clocks as undoable commands and the
// fit from stored peaks against known clocks (headless sync --project: tests/core/commands).
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/sync/sync_session.h"
#include "test_support.h"

namespace s4d::sync {
namespace {

struct Project {
  test::TempDir dir{"syncsession"};
  ProjectStore store{dir.path() / "p.s4dproj"};
  UndoStack undo{store};
  SyncSession session{store, [this](std::unique_ptr<Command> c) { undo.push(std::move(c)); }};
};

// Peaks of four jumps seen by the three clocks: video t_m = (1 + 50e-6) t + 1000.25,
// IMU t_m = t + 998.5.
void markFourJumps(SyncSession& s) {
  for (const double m : {1002.0, 1006.5, 1011.0, 1016.0}) {
    s.addPeak(PeakStream::Lidar, m);
    s.addPeak(PeakStream::Rgb, (m - 1000.25) / (1 + 50e-6));
    s.addPeak(PeakStream::Mocap, m - 998.5);
  }
}

TEST(SyncSession, EditsAreUndoableOneStepEach) {
  Project p;
  const std::string key = p.session.addPeak(PeakStream::Rgb, 3.25);
  EXPECT_EQ(key, "rgb/0");
  EXPECT_EQ(p.session.addPeak(PeakStream::Rgb, 7.5), "rgb/1");
  ASSERT_EQ(p.session.peaksOf(PeakStream::Rgb).size(), 2u);
  const auto stored = p.store.get(annotation_kinds::kSyncPeak, "rgb/0");
  ASSERT_TRUE(stored);
  EXPECT_EQ(nlohmann::json::parse(*stored)["time"], 3.25);
  EXPECT_EQ(nlohmann::json::parse(*stored)["source"], "manual");

  // A drag: many moves with one tag are one undo step.
  for (const double t : {3.3, 3.4, 3.45}) p.session.movePeak(key, t, "drag1");
  EXPECT_EQ(p.undo.count(), 3u);
  EXPECT_DOUBLE_EQ(p.session.find(key)->time, 3.45);
  p.session.deletePeak("rgb/1");
  EXPECT_EQ(p.session.peaksOf(PeakStream::Rgb).size(), 1u);
  ASSERT_TRUE(p.undo.undo());  // the delete
  p.session.reload();
  EXPECT_EQ(p.session.peaksOf(PeakStream::Rgb).size(), 2u);
  ASSERT_TRUE(p.undo.undo());  // the whole drag
  p.session.reload();
  EXPECT_DOUBLE_EQ(p.session.find(key)->time, 3.25);
  EXPECT_THROW(p.session.movePeak("rgb/9", 1.0), InvalidArgument);
  EXPECT_THROW(p.session.addPeak(PeakStream::Lidar, std::nan("")), InvalidArgument);
  EXPECT_THROW(p.session.deletePeak("lidar/0"), InvalidArgument);
}

TEST(SyncSession, SuggestionsAcceptedAsOneStepReplaceAutoPeaksOnly) {
  Project p;
  p.session.addPeak(PeakStream::Lidar, 1010.0, "manual");
  p.session.setSuggestions({{PeakStream::Lidar, "", 1002.0, "auto", 0.9},
                            {PeakStream::Rgb, "", 1.75, "auto", 0.8},
                            {PeakStream::Rgb, "", 6.25, "auto", 0.7}});
  EXPECT_EQ(p.session.acceptSuggestions(), 3u);
  EXPECT_EQ(p.undo.count(), 2u);
  EXPECT_EQ(p.session.peaks().size(), 4u);
  EXPECT_TRUE(p.session.suggestions().empty());
  // New suggestions replace the auto peaks, the manual one stays.
  p.session.setSuggestions({{PeakStream::Lidar, "", 1003.0, "auto", 1}});
  p.session.acceptSuggestions({PeakStream::Lidar});
  const auto lidar = p.session.peaksOf(PeakStream::Lidar);
  ASSERT_EQ(lidar.size(), 2u);
  EXPECT_DOUBLE_EQ(lidar[0].time, 1003.0);
  EXPECT_EQ(lidar[1].source, "manual");
  EXPECT_EQ(p.session.peaksOf(PeakStream::Rgb).size(), 2u);
  ASSERT_TRUE(p.undo.undo());
  p.session.reload();
  EXPECT_DOUBLE_EQ(p.session.peaksOf(PeakStream::Lidar)[0].time, 1002.0);
  ASSERT_TRUE(p.undo.undo());
  p.session.reload();
  EXPECT_EQ(p.session.peaks().size(), 1u);
  // Confirming one suggestion stores it as auto.
  p.session.setSuggestions({{PeakStream::Mocap, "", 4.5, "auto", 1}});
  const std::string key = p.session.confirmSuggestion(0);
  EXPECT_EQ(p.session.find(key)->source, "auto");
  EXPECT_THROW(p.session.confirmSuggestion(0), InvalidArgument);
}

TEST(SyncSession, FitGivesKnownClocksResidualsAndStoresThemUndoably) {
  Project p;
  markFourJumps(p.session);
  p.session.movePeak("rgb/2", p.session.find("rgb/2")->time + 0.010);  // 10 ms of noise
  const SessionFit fit = p.session.fit();
  ASSERT_TRUE(fit.mocap.fit) << fit.mocap.message;
  ASSERT_TRUE(fit.rgb.fit) << fit.rgb.message;
  EXPECT_NEAR(fit.mocap.fit->clock.segments[0].model.offset, 998.5, 1e-6);
  EXPECT_NEAR(fit.mocap.fit->clock.segments[0].model.drift, 0, 1e-9);
  EXPECT_FALSE(fit.rgb.frameDrop());
  EXPECT_NEAR(fit.rgb.fit->clock.segments[0].model.offset, 1000.25, 0.01);
  ASSERT_TRUE(fit.residualOf("rgb/2"));
  EXPECT_LT(*fit.residualOf("rgb/2"), -0.005);  // the moved peak is 10 ms late
  EXPECT_NEAR(*fit.residualOf("mocap/1"), 0, 1e-6);
  EXPECT_FALSE(fit.residualOf("rgb/9"));

  const std::size_t before = p.undo.count();
  p.session.storeClocks(fit);
  EXPECT_EQ(p.undo.count(), before + 1);
  const auto clock = p.store.get(annotation_kinds::kClockModel, "mocap");
  ASSERT_TRUE(clock);
  const auto parsed = parseClockValue(*clock);
  ASSERT_TRUE(parsed);
  EXPECT_NEAR(parsed->toMaster(10.0), 1008.5, 1e-6);
  EXPECT_NEAR(nlohmann::json::parse(*clock)["scale"].get<double>(), 1.0, 1e-9);
  ASSERT_TRUE(p.undo.undo());
  EXPECT_FALSE(p.store.get(annotation_kinds::kClockModel, "mocap"));
  EXPECT_FALSE(p.store.get(annotation_kinds::kClockModel, "rgb"));
  EXPECT_FALSE(parseClockValue("{\"scale\": 1}"));
  EXPECT_FALSE(parseClockValue("not json"));
}

TEST(SyncSession, FrameDropInStoredPeaksIsFlagged) {
  Project p;
  for (const double m : {1002.0, 1006.5, 1011.0, 1016.0}) p.session.addPeak(PeakStream::Lidar, m);
  // The video lost 0.4 s between its second and third jump.
  for (const double v : {1.75, 6.25, 10.35, 15.35}) p.session.addPeak(PeakStream::Rgb, v);
  const SessionFit fit = p.session.fit({{}, {}, 30.0});
  ASSERT_TRUE(fit.rgb.fit) << fit.rgb.message;
  EXPECT_TRUE(fit.rgb.frameDrop());
  ASSERT_EQ(fit.rgb.fit->clock.segments.size(), 2u);
  EXPECT_NEAR(fit.rgb.fit->clock.segments[1].model.offset, 1000.65, 1e-6);
  EXPECT_NEAR(*fit.residualOf("rgb/3"), 0, 1e-6);
  // No IMU peaks: no IMU fit, a message.
  EXPECT_FALSE(fit.mocap.fit);
  EXPECT_FALSE(fit.mocap.message.empty());
  EXPECT_THROW(p.session.storeClocks(SessionFit{}), InvalidArgument);
}

}  // namespace
}  // namespace s4d::sync
