// ProjectStore: the per-frame items table (track boxes, keypoint edits, ...).
#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/project_store.h"
#include "core/project/sqlite_db.h"

namespace s4d {

std::optional<std::string> ProjectStore::getFrameItem(std::string_view kind, std::int64_t track,
                                                      std::int64_t frame) {
  auto& s = db_->cached("SELECT value FROM frame_items WHERE kind=?1 AND track=?2 AND frame=?3");
  sql::ResetOnExit reset(s);
  s.bind(1, kind).bind(2, track).bind(3, frame);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void ProjectStore::putFrameItem(std::string_view kind, std::int64_t track, std::int64_t frame,
                                std::string_view jsonValue) {
  std::string value;
  try {
    value = nlohmann::json::parse(jsonValue).dump();
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument("value of " + std::string(kind) + " track " + std::to_string(track) +
                          " frame " + std::to_string(frame) + " is not valid JSON: " + e.what());
  }
  auto& s = db_->cached(
      "INSERT INTO frame_items(kind, track, frame, value, updated_at) VALUES(?1, ?2, ?3, ?4, "
      "strftime('%Y-%m-%dT%H:%M:%fZ','now')) ON CONFLICT(kind, track, frame) DO UPDATE SET "
      "value=excluded.value, updated_at=excluded.updated_at");
  s.bind(1, kind).bind(2, track).bind(3, frame).bind(4, value).run();
  noteChange({StoreChange::Table::FrameItem, std::string(kind), {}, track, frame});
}

bool ProjectStore::eraseFrameItem(std::string_view kind, std::int64_t track, std::int64_t frame) {
  auto& s = db_->cached("DELETE FROM frame_items WHERE kind=?1 AND track=?2 AND frame=?3");
  s.bind(1, kind).bind(2, track).bind(3, frame).run();
  const bool existed = db_->changes() > 0;
  if (existed) noteChange({StoreChange::Table::FrameItem, std::string(kind), {}, track, frame});
  return existed;
}

std::vector<FrameItem> ProjectStore::trackItems(std::string_view kind, std::int64_t track,
                                                std::int64_t firstFrame, std::int64_t lastFrame) {
  auto& s = db_->cached(
      "SELECT track, frame, value FROM frame_items WHERE kind=?1 AND track=?2 AND frame>=?3 "
      "AND frame<=?4 ORDER BY frame");
  sql::ResetOnExit reset(s);
  s.bind(1, kind).bind(2, track).bind(3, firstFrame).bind(4, lastFrame);
  std::vector<FrameItem> out;
  while (s.step()) out.push_back({s.integer(0), s.integer(1), s.text(2)});
  return out;
}

std::vector<FrameItem> ProjectStore::frameItems(std::string_view kind, std::int64_t frame) {
  auto& s = db_->cached(
      "SELECT track, frame, value FROM frame_items WHERE kind=?1 AND frame=?2 ORDER BY track");
  sql::ResetOnExit reset(s);
  s.bind(1, kind).bind(2, frame);
  std::vector<FrameItem> out;
  while (s.step()) out.push_back({s.integer(0), s.integer(1), s.text(2)});
  return out;
}

std::vector<std::int64_t> ProjectStore::tracks(std::string_view kind) {
  auto& s = db_->cached("SELECT DISTINCT track FROM frame_items WHERE kind=?1 ORDER BY track");
  sql::ResetOnExit reset(s);
  s.bind(1, kind);
  std::vector<std::int64_t> out;
  while (s.step()) out.push_back(s.integer(0));
  return out;
}

}  // namespace s4d
