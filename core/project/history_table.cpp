#include "core/project/history_table.h"

#include "core/base/error.h"
#include "core/project/project_store.h"
#include "core/project/sqlite_db.h"

namespace s4d {

std::vector<HistoryRow> HistoryTable::rows() {
  auto s = store_.database().prepare("SELECT seq, type, text, payload FROM history ORDER BY seq");
  std::vector<HistoryRow> out;
  while (s.step()) {
    out.push_back({s.integer(0), s.text(1), s.text(2), s.text(3)});
    if (out.size() > 1 && out.back().seq != out[out.size() - 2].seq + 1)
      throw FormatError(store_.file().string(),
                        "undo history has a gap before entry " + std::to_string(out.back().seq));
  }
  return out;
}

HistoryState HistoryTable::state() {
  auto& s = store_.database().cached("SELECT applied_seq, clean_seq FROM history_state WHERE id=1");
  sql::ResetOnExit reset(s);
  if (!s.step()) throw FormatError(store_.file().string(), "undo history state is missing");
  return {s.integer(0), s.optionalInteger(1)};
}

void HistoryTable::saveState(const HistoryState& state) {
  auto& s = store_.database().cached(
      "INSERT INTO history_state(id, applied_seq, clean_seq) VALUES(1, ?1, ?2) "
      "ON CONFLICT(id) DO UPDATE SET applied_seq=excluded.applied_seq, "
      "clean_seq=excluded.clean_seq");
  s.bind(1, state.appliedSeq).bind(2, state.cleanSeq).run();
}

void HistoryTable::insert(const HistoryRow& row) {
  auto& s = store_.database().cached(
      "INSERT INTO history(seq, type, text, payload, created_at) VALUES(?1, ?2, ?3, ?4, "
      "strftime('%Y-%m-%dT%H:%M:%fZ','now'))");
  s.bind(1, row.seq).bind(2, row.type).bind(3, row.text).bind(4, row.payload).run();
}

void HistoryTable::update(const HistoryRow& row) {
  auto& s =
      store_.database().cached("UPDATE history SET type=?2, text=?3, payload=?4 WHERE seq=?1");
  s.bind(1, row.seq).bind(2, row.type).bind(3, row.text).bind(4, row.payload).run();
}

void HistoryTable::eraseAfter(std::int64_t seq) {
  store_.database().cached("DELETE FROM history WHERE seq > ?1").bind(1, seq).run();
}

void HistoryTable::eraseUpTo(std::int64_t seq) {
  store_.database().cached("DELETE FROM history WHERE seq <= ?1").bind(1, seq).run();
}

std::int64_t HistoryTable::size() {
  return store_.database().queryInteger("SELECT count(*) FROM history");
}

}  // namespace s4d
