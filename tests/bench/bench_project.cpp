// Project store figures: an acknowledged edit (push, fsync-bound), the same edit without
// its own fsync (CPU cost, inside a batch transaction), undo, and reopening a project
// whose history holds 10,000 steps (open + schema checks + rebuilding the undo stack).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "core/base/log.h"
#include "core/project/annotation_commands.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace {
using namespace s4d;

std::unique_ptr<Command> moveBox(std::int64_t i) {
  return std::make_unique<SetFrameItemCommand>(
      "track.box", i % 7, i % 2000,
      "{\"box\":[" + std::to_string(i % 640) + ",120.5,300.25,480],\"conf\":0.93}", "Move box");
}

void BM_PushAcknowledged(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  test::TempDir dir("bench");
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  std::int64_t i = 0;
  for (auto _ : state) stack.push(moveBox(i++));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PushAcknowledged)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_PushInsideBatch(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  test::TempDir dir("bench");
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  ProjectStore::Transaction batch(store);
  std::int64_t i = 0;
  for (auto _ : state) stack.push(moveBox(i++));
  batch.commit();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PushInsideBatch)->Unit(benchmark::kMicrosecond);

void BM_UndoAcknowledged(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  test::TempDir dir("bench");
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  {
    ProjectStore::Transaction batch(store);
    for (int i = 0; i < 10000; ++i) stack.push(moveBox(i));
    batch.commit();
  }
  for (auto _ : state) {
    if (!stack.canUndo()) {
      state.PauseTiming();
      while (stack.redo()) {
      }
      state.ResumeTiming();
    }
    stack.undo();
  }
}
BENCHMARK(BM_UndoAcknowledged)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_Reopen10kHistory(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  test::TempDir dir("bench");
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    UndoStack stack(store);
    ProjectStore::Transaction batch(store);
    for (int i = 0; i < 10000; ++i) stack.push(moveBox(i));
    batch.commit();
  }
  for (auto _ : state) {
    ProjectStore store(file);
    UndoStack stack(store);
    benchmark::DoNotOptimize(stack.count());
    if (stack.count() != 10000) state.SkipWithError("history not restored");
  }
}
BENCHMARK(BM_Reopen10kHistory)->Unit(benchmark::kMillisecond);

void BM_Reopen10kHistoryNoVerify(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  test::TempDir dir("bench");
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    UndoStack stack(store);
    ProjectStore::Transaction batch(store);
    for (int i = 0; i < 10000; ++i) stack.push(moveBox(i));
    batch.commit();
  }
  ProjectOpenOptions options;
  options.verifyOnOpen = false;
  for (auto _ : state) {
    ProjectStore store(file, options);
    UndoStack stack(store);
    benchmark::DoNotOptimize(stack.count());
  }
}
BENCHMARK(BM_Reopen10kHistoryNoVerify)->Unit(benchmark::kMillisecond);

}  // namespace
