// BVH reader: a token walk over HIERARCHY, then one line per frame for MOTION.

#include <cmath>
#include <vector>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/job.h"
#include "core/base/limits.h"
#include "core/formats/bvh.h"
#include "core/formats/text_lines.h"

namespace s4d {

namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// Whitespace-separated tokens with the line each one is on.
class Tokens {
 public:
  Tokens(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  bool next(std::string_view& token) {
    skipSpace();
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
    token = text_.substr(start, pos_ - start);
    tokenLine_ = line_;
    return true;
  }
  std::string_view expect(const char* what) {
    std::string_view token;
    if (!next(token)) fail(std::string("file ends where ") + what + " was expected (truncated?)");
    return token;
  }
  // The rest of the current line, trimmed (joint names may contain spaces).
  std::string_view restOfLine() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    tokenLine_ = line_;
    return text::trim(text_.substr(start, pos_ - start));
  }
  double expectNumber(const char* what) {
    const std::string_view token = expect(what);
    double v = 0;
    if (!text::parseDouble(token, v))
      fail(std::string(what) + ": '" + std::string(token) + "' is not a number");
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }
  int tokenLine() const { return tokenLine_; }
  [[noreturn]] void fail(const std::string& problem) const {
    throw FormatError(file_, "line " + std::to_string(tokenLine_) + ": " + problem);
  }

 private:
  void skipSpace() {
    while (pos_ < text_.size() && isSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int tokenLine_ = 1;
};

bool parseChannel(std::string_view name, BvhChannel& out) {
  static constexpr BvhChannel kAll[] = {BvhChannel::Xposition, BvhChannel::Yposition,
                                        BvhChannel::Zposition, BvhChannel::Xrotation,
                                        BvhChannel::Yrotation, BvhChannel::Zrotation};
  for (BvhChannel c : kAll) {
    if (name == bvhChannelName(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out(1, '\'');
  out.append(s.substr(0, kMax));
  out.append(s.size() > kMax ? "...'" : "'");
  return out;
}

// Reads one ROOT block (the ROOT keyword already consumed) into motion.joints.
void parseRootBlock(Tokens& tokens, BvhMotion& motion) {
  std::vector<int> open;  // joints whose '{' is not closed yet
  std::vector<bool> hasChannels;
  auto openJoint = [&](std::string name, int parent, bool endSite) {
    if (tokens.expect("'{'") != "{") tokens.fail("expected '{' after " + quote(name));
    BvhJoint j;
    j.name = std::move(name);
    j.parent = parent;
    j.endSite = endSite;
    j.firstChannel = motion.channelCount;
    motion.joints.push_back(std::move(j));
    hasChannels.push_back(false);
    open.push_back(static_cast<int>(motion.joints.size()) - 1);
  };
  const std::string_view rootName = tokens.restOfLine();
  if (rootName.empty()) tokens.fail("ROOT without a name");
  openJoint(std::string(rootName), -1, false);

  while (!open.empty()) {
    const int current = open.back();
    const std::string_view token = tokens.expect("'}'");
    if (token == "OFFSET") {
      Eigen::Vector3d offset;
      for (int a = 0; a < 3; ++a) offset[a] = tokens.expectNumber("OFFSET value");
      motion.joints[std::size_t(current)].offset = offset;
    } else if (token == "CHANNELS") {
      BvhJoint& joint = motion.joints[std::size_t(current)];
      if (joint.endSite) tokens.fail("an End Site cannot have CHANNELS");
      if (hasChannels[std::size_t(current)])
        tokens.fail("joint " + quote(joint.name) + " has two CHANNELS lines");
      hasChannels[std::size_t(current)] = true;
      const double count = tokens.expectNumber("CHANNELS count");
      if (count < 0 || count > 6 || count != std::floor(count))
        tokens.fail("CHANNELS count " + std::to_string(count) + " is not an integer in 0..6");
      joint.firstChannel = motion.channelCount;
      for (int c = 0; c < static_cast<int>(count); ++c) {
        const std::string_view name = tokens.expect("a channel name");
        BvhChannel channel;
        if (!parseChannel(name, channel))
          tokens.fail("unknown channel " + quote(name) + " in joint " + quote(joint.name) +
                      " (expected X/Y/Z + position/rotation)");
        joint.channels.push_back(channel);
      }
      motion.channelCount += static_cast<int>(count);
    } else if (token == "JOINT") {
      if (motion.joints[std::size_t(current)].endSite)
        tokens.fail("an End Site cannot have child joints");
      const std::string_view name = tokens.restOfLine();
      if (name.empty()) tokens.fail("JOINT without a name");
      openJoint(std::string(name), current, false);
    } else if (token == "End") {
      if (motion.joints[std::size_t(current)].endSite)
        tokens.fail("an End Site cannot have child joints");
      if (tokens.restOfLine() != "Site") tokens.fail("expected 'End Site'");
      openJoint("End Site", current, true);
    } else if (token == "}") {
      open.pop_back();
    } else {
      tokens.fail("unexpected " + quote(token) + " in joint " +
                  quote(motion.joints[std::size_t(current)].name));
    }
  }
}

// Parses the numbers of one frame line straight into `out`; returns how many there were
// (stops counting past `expected + 1`).
int parseFrameLine(const text::LineCursor& cursor, std::string_view line, double* out, int expected,
                   int frameIndex) {
  int count = 0;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && isSpace(line[i])) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (count >= expected) return count + 1;
    const std::string_view token = line.substr(start, i - start);
    double v = 0;
    if (!text::parseDouble(token, v))
      cursor.fail("frame " + std::to_string(frameIndex) + ", value " + std::to_string(count + 1) +
                  ": " + quote(token) + " is not a number");
    if (!std::isfinite(v))
      cursor.fail("frame " + std::to_string(frameIndex) + ", value " + std::to_string(count + 1) +
                  " is not finite");
    out[count++] = v;
  }
  return count;
}

}  // namespace

BvhMotion parseBvh(std::string_view text, const std::string& sourceName, JobContext* job) {
  BvhMotion motion;
  Tokens tokens(text, sourceName);
  std::string_view token;
  if (!tokens.next(token)) throw FormatError(sourceName, "empty file, not a BVH");
  if (token != "HIERARCHY") tokens.fail("a BVH file starts with HIERARCHY, found " + quote(token));
  while (true) {
    if (!tokens.next(token)) tokens.fail("no MOTION section (truncated?)");
    if (token == "MOTION") break;
    if (token != "ROOT") tokens.fail("expected ROOT or MOTION, found " + quote(token));
    parseRootBlock(tokens, motion);
  }
  if (motion.joints.empty()) tokens.fail("MOTION before any ROOT joint");

  token = tokens.expect("'Frames:'");
  std::string_view framesText;
  if (token == "Frames:")
    framesText = tokens.expect("the frame count");
  else if (token.substr(0, 7) == "Frames:")
    framesText = token.substr(7);
  else
    tokens.fail("expected 'Frames:' after MOTION, found " + quote(token));
  std::int64_t frames = 0;
  if (!text::parseInt64(framesText, frames) || frames < 0 || frames > 1'000'000'000)
    tokens.fail("Frames: " + quote(framesText) + " is not a frame count");
  if (tokens.expect("'Frame Time:'") != "Frame" || tokens.expect("'Time:'") != "Time:")
    tokens.fail("expected 'Frame Time:' after the frame count");
  motion.frameTime = tokens.expectNumber("Frame Time");
  if (!(motion.frameTime > 0)) tokens.fail("Frame Time must be positive");
  const int frameTimeLine = tokens.tokenLine();
  if (!tokens.restOfLine().empty()) tokens.fail("unexpected text after Frame Time");

  if (frames > 0 && motion.channelCount == 0)
    throw FormatError(sourceName, "the hierarchy has no CHANNELS but MOTION has frames");
  const auto valueCount = std::uint64_t(frames) * std::uint64_t(motion.channelCount);
  limits::checkAllocation(sourceName, valueCount, sizeof(double), "MOTION Frames x channels");
  // Every value takes at least one digit and one separator of text.
  limits::checkAllocation(sourceName, valueCount, 2, "MOTION Frames x channels", text.size() + 2);
  motion.frameCount = static_cast<int>(frames);
  motion.values.resize(valueCount);

  text::LineCursor cursor(text, sourceName);
  std::string_view line;
  while (cursor.lineNumber() < frameTimeLine && cursor.next(line)) {
  }
  int frame = 0;
  while (frame < motion.frameCount && cursor.next(line)) {
    if (text::trim(line).empty()) continue;
    const int n = parseFrameLine(cursor, line, motion.frame(frame), motion.channelCount, frame);
    if (n != motion.channelCount)
      cursor.fail("frame " + std::to_string(frame) + " has " +
                  (n > motion.channelCount ? "more than " + std::to_string(motion.channelCount)
                                           : std::to_string(n)) +
                  " values, the hierarchy has " + std::to_string(motion.channelCount) +
                  " channels");
    ++frame;
    if (job && frame % 256 == 0) {
      job->throwIfCancelled();
      job->reportProgress(double(frame) / motion.frameCount, "reading BVH");
    }
  }
  if (frame < motion.frameCount)
    throw FormatError(sourceName, "file ends after " + std::to_string(frame) + " of " +
                                      std::to_string(motion.frameCount) + " frames (truncated?)");
  while (cursor.next(line))
    if (!text::trim(line).empty())
      cursor.fail("more frame lines than 'Frames: " + std::to_string(motion.frameCount) + "'");
  return motion;
}

BvhMotion readBvh(const std::filesystem::path& path, JobContext* job) {
  const std::string content = text::readTextFile(path);
  return parseBvh(content, path.string(), job);
}

}  // namespace s4d
