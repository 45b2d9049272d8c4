#include "core/formats/text_lines.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "core/base/error.h"
#include "core/base/file_util.h"

namespace s4d::text {

namespace {
bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
}  // namespace

std::string readTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FormatError(path.string(), "is a directory, not a file");
  return readFileText(path);
}

LineCursor::LineCursor(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++lineNumber_;
  return true;
}

bool LineCursor::atEnd() const {
  for (std::size_t i = pos_; i < text_.size(); ++i)
    if (!isSpace(text_[i])) return false;
  return true;
}

void LineCursor::fail(const std::string& problem) const {
  throw FormatError(file_, "line " + std::to_string(lineNumber_) + ": " + problem);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

bool isBlankOrComment(std::string_view line, char commentChar) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == commentChar;
}

void splitWhitespace(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

void splitCommaOrWhitespace(std::string_view line, std::vector<std::string_view>& out) {
  const std::string_view t = trim(line);
  if (t.find(',') == std::string_view::npos) {
    splitWhitespace(t, out);
    return;
  }
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = t.find(',', start);
    const std::size_t stop = comma == std::string_view::npos ? t.size() : comma;
    out.push_back(trim(t.substr(start, stop - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

bool parseDouble(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  // Out-of-range values (1e999) are reported as such by from_chars; treat them as not
  // numbers so that callers report the token.
  return ec == std::errc() && ptr == end;
}

bool parseInt64(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

void appendFixed(std::string& out, double value, int decimals) {
  char buf[400];
  const auto [ptr, ec] =
      std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::fixed, decimals);
  if (ec != std::errc()) {
    appendShortest(out, value);
    return;
  }
  out.append(buf, ptr);
}

void appendTrimmed(std::string& out, double value, int decimals) {
  const std::size_t start = out.size();
  appendFixed(out, value, decimals);
  if (out.find('.', start) != std::string::npos && std::isfinite(value)) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  if (out.compare(start, std::string::npos, "-0") == 0) out.erase(start, 1);
}

void appendShortest(std::string& out, double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  out.append(buf, ec == std::errc() ? ptr : buf);
}

void appendInt(std::string& out, std::int64_t value) {
  char buf[24];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  out.append(buf, ptr);
}

}  // namespace s4d::text
