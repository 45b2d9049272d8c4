#pragma once
// Helpers shared by the text readers and writers of core/formats: a line cursor that counts
// lines for error messages, locale-independent number parsing and compact number printing.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace s4d::text {

// readFileText with a clear FormatError for a directory (readFileText would try to allocate
// the directory's bogus size).
std::string readTextFile(const std::filesystem::path& path);

// Walks the lines of a text held in memory. Accepts LF and CRLF line ends; line numbers
// start at 1. Errors thrown through fail() read "<file>: line N: <problem>".
class LineCursor {
 public:
  LineCursor(std::string_view text, std::string file);

  // Next line without its line end; false at the end of the text.
  bool next(std::string_view& line);
  int lineNumber() const { return lineNumber_; }
  const std::string& file() const { return file_; }
  // True when the rest of the text holds only whitespace.
  bool atEnd() const;

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int lineNumber_ = 0;
  std::string file_;
};

// Removes leading and trailing spaces, tabs, CR and LF.
std::string_view trim(std::string_view s);
// True when the line is empty after trimming or starts (after spaces) with `commentChar`.
bool isBlankOrComment(std::string_view line, char commentChar);

// Splits on runs of whitespace; a line with no tokens gives an empty vector.
void splitWhitespace(std::string_view line, std::vector<std::string_view>& out);
// Splits on commas with optional whitespace around them, or on whitespace when the line has
// no comma. Empty fields between two commas are kept (as empty views) so callers can report
// them.
void splitCommaOrWhitespace(std::string_view line, std::vector<std::string_view>& out);

// Parses the whole token as a number ("1e-3", "-.5", "nan" and "inf" included). False when
// the token is not entirely a number.
bool parseDouble(std::string_view token, double& value);
// Parses the whole token as a base-10 integer.
bool parseInt64(std::string_view token, std::int64_t& value);

// Appends `value` with exactly `decimals` digits after the point (printf "%.Nf").
void appendFixed(std::string& out, double value, int decimals);
// As appendFixed, then drops trailing zeros and a trailing point ("57.307000" -> "57.307",
// "399.000000" -> "399"). Negative zero prints as "0".
void appendTrimmed(std::string& out, double value, int decimals);
// Shortest text that reads back to exactly the same double.
void appendShortest(std::string& out, double value);
void appendInt(std::string& out, std::int64_t value);

}  // namespace s4d::text
