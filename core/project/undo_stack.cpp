#include "core/project/undo_stack.h"

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/project/history_table.h"
#include "core/project/project_store.h"

namespace s4d {

UndoStack::UndoStack(ProjectStore& store, UndoStackOptions options)
    : store_(store), options_(std::move(options)) {
  load();
  if (options_.limit > 0 && entries_.size() > options_.limit) setLimit(options_.limit);
}

UndoStack::~UndoStack() = default;

const CommandRegistry& UndoStack::registry() const {
  return options_.registry ? *options_.registry : CommandRegistry::global();
}

void UndoStack::load() {
  HistoryTable table(store_);
  const auto rows = table.rows();
  const HistoryState state = table.state();
  const std::string file = store_.file().string();
  const std::int64_t first = rows.empty() ? state.appliedSeq + 1 : rows.front().seq;
  const std::int64_t last = rows.empty() ? state.appliedSeq : rows.back().seq;
  if (state.appliedSeq < first - 1 || state.appliedSeq > last)
    throw FormatError(file, "undo history position " + std::to_string(state.appliedSeq) +
                                " lies outside its entries");
  std::vector<Entry> entries;
  entries.reserve(rows.size());
  try {
    for (const auto& row : rows) {
      try {
        entries.push_back({row.seq, registry().create(row.type, row.payload)});
      } catch (const InvalidArgument& e) {
        throw FormatError(file, "undo history entry " + std::to_string(row.seq) + " ('" + row.text +
                                    "') cannot be read: " + e.what());
      }
    }
  } catch (const FormatError& e) {
    if (!options_.discardUnreadableHistory) throw;
    log::warning(e.what(), "; the undo history is discarded");
    entries.clear();
    ProjectStore::Transaction tx(store_);
    table.eraseAfter(INT64_MIN);
    table.saveState({state.appliedSeq, std::nullopt});
    tx.commit();
    baseSeq_ = state.appliedSeq;
    index_ = 0;
    cleanSeq_.reset();
    entries_.clear();
    return;
  }
  entries_ = std::move(entries);
  baseSeq_ = first - 1;
  index_ = static_cast<std::size_t>(state.appliedSeq - baseSeq_);
  cleanSeq_ = state.cleanSeq;
}

std::optional<std::int64_t> UndoStack::cleanAfterTrim(std::int64_t newBase) const {
  if (cleanSeq_ && *cleanSeq_ < newBase) return std::nullopt;
  return cleanSeq_;
}

bool UndoStack::tryMerge(Command& command) {
  if (index_ == 0 || cleanSeq_ == appliedSeq()) return false;
  Entry& top = entries_[index_ - 1];
  if (!top.command->mergeWith(command)) return false;
  HistoryTable table(store_);
  table.eraseAfter(top.seq);
  table.update({top.seq, top.command->typeName(), top.command->text(), top.command->toJson()});
  return true;
}

void UndoStack::push(std::unique_ptr<Command> command) {
  if (!command) throw InvalidArgument("UndoStack::push: no command");
  entries_.reserve(index_ + 1);  // no allocation may fail after the commit
  // The top command's payload, to take a merge back in memory if the write fails.
  std::optional<std::string> topBefore;
  if (index_ > 0) topBefore = entries_[index_ - 1].command->toJson();
  bool merged = false;
  try {
    ProjectStore::Transaction tx(store_);
    command->apply(store_);
    merged = tryMerge(*command);
    if (merged) {
      if (cleanSeq_ && *cleanSeq_ > appliedSeq())
        HistoryTable(store_).saveState({appliedSeq(), std::nullopt});
      tx.commit();
    } else {
      pushNew(std::move(command), tx);
      return;
    }
  } catch (...) {
    if (merged && topBefore) {
      auto& top = entries_[index_ - 1].command;
      top = registry().create(top->typeName(), *topBefore);
    }
    throw;
  }
  entries_.resize(index_);
  if (cleanSeq_ && *cleanSeq_ > appliedSeq()) cleanSeq_.reset();
  notify();
}

void UndoStack::pushNew(std::unique_ptr<Command> command, ProjectStore::Transaction& tx) {
  HistoryTable table(store_);
  const std::int64_t seq = appliedSeq() + 1;
  table.eraseAfter(appliedSeq());
  table.insert({seq, command->typeName(), command->text(), command->toJson()});
  std::optional<std::int64_t> clean = cleanSeq_;
  if (clean && *clean > appliedSeq()) clean.reset();  // it was in the dropped redo branch
  std::int64_t newBase = baseSeq_;
  const std::size_t kept = index_ + 1;
  if (options_.limit > 0 && kept > options_.limit) {
    newBase += static_cast<std::int64_t>(kept - options_.limit);
    table.eraseUpTo(newBase);
    if (clean && *clean < newBase) clean.reset();
  }
  table.saveState({seq, clean});
  tx.commit();

  entries_.resize(index_);
  entries_.push_back({seq, std::move(command)});
  entries_.erase(entries_.begin(), entries_.begin() + (newBase - baseSeq_));
  baseSeq_ = newBase;
  index_ = entries_.size();
  cleanSeq_ = clean;
  notify();
}

bool UndoStack::undo() {
  if (!canUndo()) return false;
  ProjectStore::Transaction tx(store_);
  entries_[index_ - 1].command->revert(store_);
  HistoryTable(store_).saveState({appliedSeq() - 1, cleanSeq_});
  tx.commit();
  --index_;
  notify();
  return true;
}

bool UndoStack::redo() {
  if (!canRedo()) return false;
  Entry& entry = entries_[index_];
  const std::string before = entry.command->toJson();
  try {
    ProjectStore::Transaction tx(store_);
    entry.command->apply(store_);
    HistoryTable table(store_);
    // Re-applying may capture state again (an old value); keep the stored payload in step.
    table.update(
        {entry.seq, entry.command->typeName(), entry.command->text(), entry.command->toJson()});
    table.saveState({appliedSeq() + 1, cleanSeq_});
    tx.commit();
  } catch (...) {
    entry.command = registry().create(entry.command->typeName(), before);
    throw;
  }
  ++index_;
  notify();
  return true;
}

std::string UndoStack::undoText() const {
  return canUndo() ? entries_[index_ - 1].command->text() : std::string();
}

std::string UndoStack::redoText() const {
  return canRedo() ? entries_[index_].command->text() : std::string();
}

void UndoStack::setClean() {
  HistoryTable(store_).saveState({appliedSeq(), appliedSeq()});
  cleanSeq_ = appliedSeq();
  notify();
}

bool UndoStack::isClean() const {
  return cleanSeq_ == appliedSeq();
}

std::optional<std::size_t> UndoStack::cleanIndex() const {
  if (!cleanSeq_ || *cleanSeq_ < baseSeq_ ||
      *cleanSeq_ > baseSeq_ + static_cast<std::int64_t>(entries_.size()))
    return std::nullopt;
  return static_cast<std::size_t>(*cleanSeq_ - baseSeq_);
}

void UndoStack::setLimit(std::size_t limit) {
  options_.limit = limit;
  if (limit == 0 || index_ <= limit) {
    // Only applied steps count against the limit; a long redo branch is left alone.
    return;
  }
  const std::int64_t newBase = baseSeq_ + static_cast<std::int64_t>(index_ - limit);
  const auto clean = cleanAfterTrim(newBase);
  ProjectStore::Transaction tx(store_);
  HistoryTable table(store_);
  table.eraseUpTo(newBase);
  table.saveState({appliedSeq(), clean});
  tx.commit();
  const auto dropped = static_cast<std::size_t>(newBase - baseSeq_);
  entries_.erase(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(dropped));
  index_ -= dropped;
  baseSeq_ = newBase;
  cleanSeq_ = clean;
  notify();
}

void UndoStack::clear() {
  const std::int64_t applied = appliedSeq();
  const auto clean = isClean() ? std::optional<std::int64_t>(applied) : std::nullopt;
  ProjectStore::Transaction tx(store_);
  HistoryTable table(store_);
  table.eraseAfter(INT64_MIN);
  table.saveState({applied, clean});
  tx.commit();
  entries_.clear();
  index_ = 0;
  baseSeq_ = applied;
  cleanSeq_ = clean;
  notify();
}

void UndoStack::notify() {
  if (onChange_) onChange_();
}

}  // namespace s4d
