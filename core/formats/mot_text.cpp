#include "core/formats/mot_text.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/formats/text_lines.h"

namespace s4d {

namespace {

constexpr const char* kColumnNames[] = {"frame",     "id",   "bb_left", "bb_top", "bb_width",
                                        "bb_height", "conf", "x",       "y",      "z"};

int integralColumn(const text::LineCursor& cursor, double v, int column) {
  if (v != std::floor(v) || std::abs(v) > 2e9)
    cursor.fail(std::string(kColumnNames[column]) + " (column " + std::to_string(column + 1) +
                ") must be an integer");
  return static_cast<int>(v);
}

void appendRecord(std::string& out, const MotRecord& r, const MotWriteOptions& options) {
  const Detection& d = r.detection;
  if (d.frame < 0)
    throw InvalidArgument("MOT: frame " + std::to_string(d.frame) + " cannot be written (< 0)");
  const double values[10] = {double(d.frame) + 1, double(d.trackId), d.box.x1, d.box.y1,
                             d.box.width(),       d.box.height(),    d.score,  r.extra[0],
                             r.extra[1],          r.extra[2]};
  const int columns = std::clamp(r.columnCount, 6, 10);
  for (int c = 0; c < columns; ++c) {
    if (c > 0) out.push_back(',');
    if (c < 2)
      text::appendInt(out, static_cast<std::int64_t>(values[c]));
    else
      text::appendTrimmed(out, values[c], options.decimals);
  }
  out += options.crlf ? "\r\n" : "\n";
}

// Calls onRecord(const MotRecord&) per data line. `reserve(n)` gets an upper bound of the
// record count first, so callers allocate once (a Detection is ~0.5 KB).
template <typename Reserve, typename OnRecord>
void parseMot(const std::filesystem::path& path, Reserve&& reserve, OnRecord&& onRecord) {
  const std::string content = text::readTextFile(path);
  text::LineCursor cursor(content, path.string());
  reserve(static_cast<std::size_t>(std::count(content.begin(), content.end(), '\n')) + 1);
  std::vector<std::string_view> fields;
  std::string_view line;
  while (cursor.next(line)) {
    if (text::isBlankOrComment(line, '#')) continue;
    text::splitCommaOrWhitespace(line, fields);
    if (fields.size() < 6 || fields.size() > 10)
      cursor.fail(
          "expected 6 to 10 values (frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z)"
          ", found " +
          std::to_string(fields.size()));
    double v[10] = {0, 0, 0, 0, 0, 0, 1.0, -1.0, -1.0, -1.0};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (text::parseDouble(fields[c], v[c]) && std::isfinite(v[c])) continue;
      const std::string where =
          std::string(kColumnNames[c]) + " (column " + std::to_string(c + 1) + ")";
      if (fields[c].empty()) cursor.fail(where + " is empty");
      if (!text::parseDouble(fields[c], v[c]))
        cursor.fail(where + " '" + std::string(fields[c]) + "' is not a number");
      cursor.fail(where + " is not finite");
    }
    MotRecord r;
    r.columnCount = static_cast<int>(fields.size());
    const int frame = integralColumn(cursor, v[0], 0);
    if (frame < 1) cursor.fail("frame " + std::to_string(frame) + " < 1 (frames are 1-based)");
    r.detection.frame = frame - 1;
    r.detection.trackId = integralColumn(cursor, v[1], 1);
    if (v[4] < 0 || v[5] < 0) cursor.fail("negative bb_width or bb_height");
    r.detection.box = Box2d{v[2], v[3], v[2] + v[4], v[3] + v[5]};
    r.detection.score = v[6];
    r.extra = {v[7], v[8], v[9]};
    onRecord(r);
  }
}

}  // namespace

std::vector<MotRecord> readMotRecords(const std::filesystem::path& path) {
  std::vector<MotRecord> records;
  parseMot(
      path, [&](std::size_t n) { records.reserve(n); },
      [&](const MotRecord& r) { records.push_back(r); });
  return records;
}

std::vector<Detection> readMot(const std::filesystem::path& path) {
  std::vector<Detection> out;
  parseMot(
      path, [&](std::size_t n) { out.reserve(n); },
      [&](const MotRecord& r) { out.push_back(r.detection); });
  return out;
}

void writeMotRecords(const std::filesystem::path& path, const std::vector<MotRecord>& records,
                     const MotWriteOptions& options) {
  std::string out;
  out.reserve(records.size() * 64);
  for (const MotRecord& r : records) appendRecord(out, r, options);
  writeFileAtomic(path, out);
}

void writeMot(const std::filesystem::path& path, const std::vector<Detection>& detections,
              const MotWriteOptions& options) {
  std::string out;
  out.reserve(detections.size() * 64);
  MotRecord r;
  for (const Detection& d : detections) {
    r.detection = d;
    appendRecord(out, r, options);
  }
  writeFileAtomic(path, out);
}

}  // namespace s4d
