// `--headless sync SEQ --auto --project P`: the peaks and clocks stored as one undo step,
// the session's refit from them giving the same clocks, and a later run reading the manual
// peaks back.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/job.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/sync/sync_session.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::sync {
namespace {

int runSync(const std::vector<std::string>& args, std::string& out) {
  std::string err;
  const int code = cli::runNamedCommand("sync", args, out, err);
  if (code != 0) out += err;
  return code;
}

TEST(CmdSync, HeadlessSyncStoresOneUndoStepAndReadsManualPeaksBack) {
  test::TempDir dir("syncproj");
  synth::SynthOptions o = synth::lightSynthOptions(20);
  o.seed = 3;
  o.lidarBeams = 128;
  o.videoOffset = 0.34;
  o.imuOffset = -1.6;
  test::generateCaptureCached(o, dir.path());
  const auto project = dir.path() / "sync.s4dproj";
  std::string out;
  ASSERT_EQ(runSync({dir.path().string(), "--auto", "--project", project.string(), "--json"}, out),
            0)
      << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["project"]["stored_clocks"].get<bool>());
  {
    ProjectStore store(project);
    UndoStack undo(store);
    EXPECT_EQ(undo.count(), 1u);  // peaks and clocks: one step
    SyncSession session(store, [&](std::unique_ptr<Command> c) { undo.push(std::move(c)); });
    EXPECT_EQ(session.peaksOf(PeakStream::Mocap).size(), j["imu"]["peaks"].size());
    EXPECT_EQ(session.peaksOf(PeakStream::Rgb).size(), j["video"]["peaks"].size());
    const auto clock = parseClockValue(*store.get(annotation_kinds::kClockModel, "rgb"));
    ASSERT_TRUE(clock);
    EXPECT_NEAR(clock->segments[0].model.offset, j["video"]["offset"].get<double>(), 1e-9);
    // The GUI's refit from the stored peaks gives the same clocks.
    const SessionFit fit = session.fit({{}, {}, 30.0});
    ASSERT_TRUE(fit.rgb.fit && fit.mocap.fit);
    EXPECT_NEAR(fit.rgb.fit->clock.segments[0].model.offset, j["video"]["offset"].get<double>(),
                1e-3);
    EXPECT_NEAR(fit.mocap.fit->clock.segments[0].model.offset, j["imu"]["offset"].get<double>(),
                1e-3);
    // The annotator moves a video peak by hand: 40 ms later.
    const SyncPeak first = session.peaksOf(PeakStream::Rgb).front();
    session.movePeak(first.key, first.time + 0.040);
    ASSERT_TRUE(undo.undo());
    ASSERT_TRUE(undo.redo());
  }
  ASSERT_EQ(runSync({dir.path().string(), "--auto", "--project", project.string(), "--json"}, out),
            0)
      << out;
  const auto again = nlohmann::json::parse(out);
  const double moved = again["video"]["peaks"][0];
  EXPECT_NEAR(moved, j["video"]["peaks"][0].get<double>() + 0.040, 1e-9);  // manual kept
  EXPECT_EQ(again["imu"]["peaks"].size(), j["imu"]["peaks"].size());
  ProjectStore store(project);
  UndoStack undo(store);
  EXPECT_EQ(undo.count(), 3u);  // first run, the move, second run
  ASSERT_TRUE(undo.undo());     // the second run's clocks go back to the first run's
  const auto clock = parseClockValue(*store.get(annotation_kinds::kClockModel, "rgb"));
  ASSERT_TRUE(clock);
  EXPECT_NEAR(clock->segments[0].model.offset, j["video"]["offset"].get<double>(), 1e-9);
  EXPECT_EQ(runSync({dir.path().string(), "--project", "x", "--apply"}, out), 2);
}

}  // namespace
}  // namespace s4d::sync
