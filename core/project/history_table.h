#pragma once
// The persistent side of the UndoStack: rows of the `history` table and the single
// `history_state` row (see migrations.h). Callers wrap changes in a store transaction.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace s4d {

class ProjectStore;

struct HistoryRow {
  std::int64_t seq = 0;
  std::string type, text, payload;
};

struct HistoryState {
  std::int64_t appliedSeq = 0;
  std::optional<std::int64_t> cleanSeq;
};

class HistoryTable {
 public:
  explicit HistoryTable(ProjectStore& store) : store_(store) {}

  // Oldest first. Throws FormatError when seq numbers have gaps.
  std::vector<HistoryRow> rows();
  HistoryState state();
  void saveState(const HistoryState& state);

  void insert(const HistoryRow& row);
  void update(const HistoryRow& row);
  void eraseAfter(std::int64_t seq);  // the redo branch
  void eraseUpTo(std::int64_t seq);   // the oldest steps beyond the limit
  std::int64_t size();

 private:
  ProjectStore& store_;
};

}  // namespace s4d
