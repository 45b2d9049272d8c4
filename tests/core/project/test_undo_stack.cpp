// UndoStack over a real project file: push/undo/redo, texts, redo branch, clean index,
// limit, merge, macro atomicity, failures rolled back, and history surviving a reopen.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/base/error.h"
#include "core/project/annotation_commands.h"
#include "core/project/history_table.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d {
namespace {

std::unique_ptr<Command> setPeak(const std::string& key, double time,
                                 const std::string& merge = {}) {
  return std::make_unique<SetAnnotationCommand>(
      "sync.peak", key, "{\"time\":" + std::to_string(time) + "}", "Move sync peak", merge);
}

std::string peak(ProjectStore& s, const std::string& key) {
  return s.get("sync.peak", key).value_or("<absent>");
}

// Puts a value, then fails: everything it did must vanish.
class FailingCommand final : public Command {
 public:
  std::string typeName() const override { return "failing"; }
  std::string text() const override { return "Fail"; }
  void apply(ProjectStore& store) override {
    store.put("sync.peak", "half", "1");
    throw Error("apply failed on purpose");
  }
  void revert(ProjectStore&) override {}
  std::string toJson() const override { return "{}"; }
};

TEST(UndoStack, PushUndoRedoWithTexts) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  EXPECT_FALSE(stack.canUndo());
  EXPECT_FALSE(stack.undo());
  stack.push(setPeak("lidar/0", 1.0));
  stack.push(std::make_unique<SetAnnotationCommand>("sync.peak", "lidar/0", "{\"time\":2.0}",
                                                    "Move sync peak again"));
  stack.push(std::make_unique<SetAnnotationCommand>("sync.peak", "lidar/0", std::nullopt));
  EXPECT_EQ(peak(store, "lidar/0"), "<absent>");
  EXPECT_EQ(stack.undoText(), "Delete sync.peak");
  EXPECT_EQ(stack.count(), 3u);
  ASSERT_TRUE(stack.undo());
  EXPECT_EQ(peak(store, "lidar/0"), R"({"time":2.0})");
  EXPECT_EQ(stack.undoText(), "Move sync peak again");
  EXPECT_EQ(stack.redoText(), "Delete sync.peak");
  ASSERT_TRUE(stack.undo());
  ASSERT_TRUE(stack.undo());
  EXPECT_EQ(peak(store, "lidar/0"), "<absent>");  // absent before the first edit
  EXPECT_FALSE(stack.canUndo());
  EXPECT_EQ(stack.undoText(), "");
  ASSERT_TRUE(stack.redo());
  EXPECT_EQ(peak(store, "lidar/0"), R"({"time":1.0})");
  EXPECT_EQ(stack.index(), 1u);
  EXPECT_TRUE(stack.canRedo());
}

TEST(UndoStack, NewPushDropsRedoBranchInMemoryAndInStore) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  for (int i = 0; i < 4; ++i) stack.push(setPeak("k" + std::to_string(i), i));
  stack.undo();
  stack.undo();
  EXPECT_EQ(HistoryTable(store).size(), 4);
  stack.push(setPeak("new", 9));
  EXPECT_EQ(stack.count(), 3u);
  EXPECT_FALSE(stack.canRedo());
  EXPECT_EQ(HistoryTable(store).size(), 3);
  EXPECT_EQ(HistoryTable(store).state().appliedSeq, 3);
  EXPECT_EQ(peak(store, "k2"), "<absent>");
  EXPECT_EQ(peak(store, "k3"), "<absent>");
}

TEST(UndoStack, HistorySurvivesReopen) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    UndoStack stack(store);
    stack.push(setPeak("a", 1));
    stack.push(setPeak("a", 2));
    stack.push(setPeak("b", 3));
    stack.setClean();
    stack.undo();  // b undone: one redo step stored
  }
  ProjectStore store(file);
  UndoStack stack(store);
  EXPECT_EQ(stack.count(), 3u);
  EXPECT_EQ(stack.index(), 2u);
  EXPECT_EQ(stack.cleanIndex(), 3u);
  EXPECT_FALSE(stack.isClean());
  EXPECT_EQ(stack.redoText(), "Move sync peak");
  ASSERT_TRUE(stack.redo());
  EXPECT_TRUE(stack.isClean());
  EXPECT_EQ(peak(store, "b"), R"({"time":3.0})");
  ASSERT_TRUE(stack.undo());
  ASSERT_TRUE(stack.undo());
  EXPECT_EQ(peak(store, "a"), R"({"time":1.0})");  // the old value came back from disk
  ASSERT_TRUE(stack.undo());
  EXPECT_EQ(peak(store, "a"), "<absent>");
}

TEST(UndoStack, CleanIndexFollowsEditsAndIsLostWithItsBranch) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  EXPECT_TRUE(stack.isClean());  // a fresh project is clean
  stack.push(setPeak("a", 1));
  EXPECT_FALSE(stack.isClean());
  stack.setClean();
  EXPECT_EQ(stack.cleanIndex(), 1u);
  stack.undo();
  EXPECT_FALSE(stack.isClean());
  stack.redo();
  EXPECT_TRUE(stack.isClean());
  stack.undo();
  stack.push(setPeak("b", 2));  // the clean state was in the dropped branch
  EXPECT_FALSE(stack.cleanIndex().has_value());
  EXPECT_FALSE(HistoryTable(store).state().cleanSeq.has_value());
}

TEST(UndoStack, LimitDropsOldestStepsFromStore) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store, {.limit = 3});
  for (int i = 0; i < 5; ++i) stack.push(setPeak("k" + std::to_string(i), i));
  EXPECT_EQ(stack.count(), 3u);
  EXPECT_EQ(HistoryTable(store).size(), 3);
  while (stack.undo()) {
  }
  EXPECT_EQ(peak(store, "k1"), R"({"time":1.0})");  // beyond the limit: stays
  EXPECT_EQ(peak(store, "k2"), "<absent>");
  stack.redo();
  stack.redo();
  stack.redo();
  stack.setLimit(1);
  EXPECT_EQ(stack.count(), 1u);
  EXPECT_EQ(HistoryTable(store).size(), 1);
  EXPECT_EQ(stack.undoText(), "Move sync peak");
}

TEST(UndoStack, MergeTagMakesOneUndoStepOfADrag) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    UndoStack stack(store);
    stack.push(setPeak("lidar/0", 1));
    for (int i = 2; i <= 10; ++i) stack.push(setPeak("lidar/0", i, "drag-7"));
    stack.push(setPeak("lidar/0", 11, "drag-8"));  // another drag
    EXPECT_EQ(stack.count(), 3u);
    EXPECT_EQ(HistoryTable(store).size(), 3);
  }
  ProjectStore store(file);
  UndoStack stack(store);
  stack.undo();
  EXPECT_EQ(peak(store, "lidar/0"), R"({"time":10.0})");
  stack.undo();  // the whole first drag
  EXPECT_EQ(peak(store, "lidar/0"), R"({"time":1.0})");
  stack.redo();
  EXPECT_EQ(peak(store, "lidar/0"), R"({"time":10.0})");
}

TEST(UndoStack, MacroIsOneAtomicStep) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    UndoStack stack(store);
    store.put("calib.ground", "ground", R"({"d": 0})");
    auto macro = std::make_unique<MacroCommand>("Refit ground");
    macro->add(std::make_unique<SetAnnotationCommand>("calib.ground", "ground", R"({"d": -1})"));
    macro->add(std::make_unique<SetFrameItemCommand>("track.box", 1, 5, "[1,2,3,4]"));
    macro->add(std::make_unique<SetAnnotationCommand>("review.item", "r1", R"({"state":"open"})"));
    stack.push(std::move(macro));
    EXPECT_EQ(stack.count(), 1u);
    EXPECT_EQ(store.getFrameItem("track.box", 1, 5), "[1,2,3,4]");
  }
  ProjectStore store(file);
  UndoStack stack(store);
  EXPECT_EQ(stack.undoText(), "Refit ground");
  ASSERT_TRUE(stack.undo());
  EXPECT_EQ(store.get("calib.ground", "ground"), R"({"d":0})");
  EXPECT_FALSE(store.getFrameItem("track.box", 1, 5));
  EXPECT_FALSE(store.get("review.item", "r1"));
  ASSERT_TRUE(stack.redo());
  EXPECT_EQ(store.get("calib.ground", "ground"), R"({"d":-1})");
  EXPECT_EQ(store.get("review.item", "r1"), R"({"state":"open"})");
}

TEST(UndoStack, FailingCommandLeavesStoreAndStackUnchanged) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  stack.push(setPeak("a", 1));
  auto macro = std::make_unique<MacroCommand>("Half");
  macro->add(setPeak("b", 2));
  macro->add(std::make_unique<FailingCommand>());
  EXPECT_THROW(stack.push(std::move(macro)), Error);
  EXPECT_EQ(peak(store, "b"), "<absent>");
  EXPECT_EQ(peak(store, "half"), "<absent>");
  EXPECT_EQ(stack.count(), 1u);
  EXPECT_EQ(HistoryTable(store).size(), 1);
  EXPECT_EQ(stack.undoText(), "Move sync peak");
}

TEST(UndoStack, ChangeCallbackFiresOnEveryChange) {
  test::TempDir dir;
  ProjectStore store(dir / "p.s4dproj");
  UndoStack stack(store);
  int calls = 0;
  stack.setChangeCallback([&] { ++calls; });
  stack.push(setPeak("a", 1));
  stack.undo();
  stack.redo();
  stack.setClean();
  stack.undo();
  stack.undo();  // nothing to undo: no call
  EXPECT_EQ(calls, 5);
}

TEST(UndoStack, UnknownCommandTypeInHistoryIsAClearErrorOrDiscarded) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  {
    ProjectStore store(file);
    UndoStack stack(store);
    stack.push(setPeak("a", 1));
    HistoryTable(store).update({1, "plugin_edit", "Plugin edit", "{}"});
  }
  try {
    ProjectStore store(file);
    UndoStack stack(store);
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("plugin_edit"), std::string::npos) << e.what();
  }
  ProjectStore store(file);
  UndoStack stack(store, {.discardUnreadableHistory = true});
  EXPECT_EQ(stack.count(), 0u);
  EXPECT_EQ(HistoryTable(store).size(), 0);
  EXPECT_EQ(peak(store, "a"), R"({"time":1.0})");  // the data stays
  stack.push(setPeak("b", 2));
  EXPECT_TRUE(stack.undo());
}

TEST(UndoStack, LyingOrGarbledHistoryIsAClearError) {
  test::TempDir dir;
  const auto file = dir / "p.s4dproj";
  auto expectLoadFails = [&](const std::string& part) {
    try {
      ProjectStore store(file);
      UndoStack stack(store);
      FAIL() << "expected FormatError mentioning " << part;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  {
    ProjectStore store(file);
    UndoStack stack(store);
    stack.push(setPeak("a", 1));
    stack.push(setPeak("a", 2));
    HistoryTable(store).saveState({7, std::nullopt});  // claims 7 applied steps
  }
  expectLoadFails("outside its entries");
  {
    ProjectStore store(file);
    HistoryTable(store).saveState({2, std::nullopt});
    HistoryTable(store).update({2, SetAnnotationCommand::kTypeName, "Move", "{\"kind\": [1,"});
  }
  expectLoadFails("undo history entry 2");
  {
    ProjectStore store(file);
    HistoryTable(store).eraseAfter(1);
    HistoryTable(store).insert(
        {3, SetAnnotationCommand::kTypeName, "Move", setPeak("a", 3)->toJson()});
  }
  expectLoadFails("gap before entry 3");
}

TEST(UndoStack, CommandsRoundTripThroughTheRegistry) {
  SetFrameItemCommand box("track.box", 3, 40, R"({"box":[1,2,3,4]})", "Move box", "drag");
  const auto copy = CommandRegistry::global().create(box.typeName(), box.toJson());
  EXPECT_EQ(copy->toJson(), box.toJson());
  EXPECT_EQ(copy->text(), "Move box");
  EXPECT_THROW(CommandRegistry::global().create("nope", "{}"), InvalidArgument);
  EXPECT_THROW(CommandRegistry::global().create(SetAnnotationCommand::kTypeName, "{\"kind\":1}"),
               InvalidArgument);
  EXPECT_THROW(SetAnnotationCommand("k", "a", std::string("{bad")), InvalidArgument);
}

}  // namespace
}  // namespace s4d
