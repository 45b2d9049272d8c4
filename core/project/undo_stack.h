#pragma once
// A persistent undo stack over a ProjectStore (no Qt; the GUI's QUndoStack mirrors it).
//
// push() applies a command and appends it to the store's history table in ONE transaction:
// when push() returns, the edit and its history entry are on disk together, or neither is.
// undo()/redo() likewise revert/apply and move the stored position atomically. Constructing
// the stack reloads the history through a CommandRegistry, so undo works across restarts.
// Pushing after undo drops the redo branch, in memory and in the store.
//
// One UndoStack per store; call it from the thread that owns the store. Pushing inside an
// outer ProjectStore::Transaction (a bulk import) is allowed and fast, but then the edits are
// durable only at the outer commit, and that outer transaction must not be rolled back: the
// stack in memory would no longer match the store (reopen to resynchronise).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/project/command.h"
#include "core/project/project_store.h"

namespace s4d {

struct UndoStackOptions {
  // Most undo steps kept (0 = unlimited); older ones are deleted from the history table.
  std::size_t limit = 0;
  // Rebuilds stored commands; nullptr = CommandRegistry::global().
  const CommandRegistry* registry = nullptr;
  // When a stored command cannot be rebuilt (a plugin is missing): false = throw
  // FormatError naming the project and the entry; true = log it and forget the whole
  // history (the annotations themselves stay as they are).
  bool discardUnreadableHistory = false;
};

class UndoStack {
 public:
  explicit UndoStack(ProjectStore& store, UndoStackOptions options = {});
  ~UndoStack();
  UndoStack(const UndoStack&) = delete;
  UndoStack& operator=(const UndoStack&) = delete;

  // Applies and records `command`, or merges it into the top one (Command::mergeWith).
  // If apply() or the write throws, nothing changed and the exception propagates.
  void push(std::unique_ptr<Command> command);
  // Return false when there is nothing to undo / redo.
  bool undo();
  bool redo();

  bool canUndo() const { return index_ > 0; }
  bool canRedo() const { return index_ < entries_.size(); }
  std::string undoText() const;  // "" when !canUndo()
  std::string redoText() const;
  // Steps held and how many of them are applied (0..count()).
  std::size_t count() const { return entries_.size(); }
  std::size_t index() const { return index_; }
  const Command& command(std::size_t i) const { return *entries_.at(i).command; }

  // Marks the current state as clean (e.g. "exported"); persisted.
  void setClean();
  bool isClean() const;
  // Index whose state is clean, or nullopt if that state can no longer be reached.
  std::optional<std::size_t> cleanIndex() const;

  std::size_t limit() const { return options_.limit; }
  // Trims the oldest steps at once when needed.
  void setLimit(std::size_t limit);
  // Forgets every step (the annotations stay as they are).
  void clear();

  // Called after every change of index, count or clean state.
  void setChangeCallback(std::function<void()> callback) { onChange_ = std::move(callback); }

 private:
  struct Entry {
    std::int64_t seq;
    std::unique_ptr<Command> command;
  };
  void load();
  const CommandRegistry& registry() const;
  std::int64_t appliedSeq() const { return baseSeq_ + static_cast<std::int64_t>(index_); }
  std::optional<std::int64_t> cleanAfterTrim(std::int64_t newBase) const;
  bool tryMerge(Command& command);
  void pushNew(std::unique_ptr<Command> command, ProjectStore::Transaction& tx);
  void notify();

  ProjectStore& store_;
  UndoStackOptions options_;
  std::vector<Entry> entries_;  // oldest first, consecutive seq numbers
  std::size_t index_ = 0;       // entries_[0, index_) are applied
  std::int64_t baseSeq_ = 0;    // seq of the state before entries_[0]
  std::optional<std::int64_t> cleanSeq_;
  std::function<void()> onChange_;
};

}  // namespace s4d
