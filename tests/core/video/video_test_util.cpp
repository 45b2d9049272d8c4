#include "video_test_util.h"

#include <gtest/gtest.h>

#include <sstream>

#include "test_support.h"

namespace s4d::test {
namespace {

std::vector<ProbeEntry> probe(const std::filesystem::path& video, const std::string& what) {
  const std::string entries =
      what == "frame" ? "frame=pts,pkt_dts,key_frame" : "packet=pts,dts,flags";
  const auto r = runCommand("ffprobe -v quiet -select_streams v:0 -show_entries " + entries +
                            " -of compact '" + video.string() + "'");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  std::vector<ProbeEntry> out;
  std::istringstream lines(r.output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(what + "|", 0) != 0) continue;
    ProbeEntry e;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, '|')) {
      const auto eq = field.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
      const auto number = [&] { return value == "N/A" ? INT64_MIN : std::stoll(value); };
      if (key == "pts") e.pts = number();
      if (key == "dts" || key == "pkt_dts") e.dts = number();
      if (key == "key_frame") e.key = value == "1";
      if (key == "flags") {
        e.key = value.find('K') != std::string::npos;
        e.discard = value.find('D') != std::string::npos;
      }
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace

std::vector<ProbeEntry> probeFrames(const std::filesystem::path& video) {
  return probe(video, "frame");
}
std::vector<ProbeEntry> probePackets(const std::filesystem::path& video) {
  return probe(video, "packet");
}

bool runFfmpeg(const std::string& args) {
  const auto r = runCommand("ffmpeg -nostdin -hide_banner -loglevel error -y " + args);
  EXPECT_EQ(r.exitCode, 0) << "ffmpeg " << args << "\n" << r.output;
  return r.exitCode == 0;
}

std::string patternFilter() {
  return "geq=lum='255*mod(floor(N/pow(2\\,floor(X/" + std::to_string(kPatternBand) +
         ")))\\,2)':cb=128:cr=128";
}

void drawPattern(ImageRgb8& image, int index) {
  for (int y = 0; y < image.height; ++y) {
    auto* row = image.row(y);
    for (int x = 0; x < image.width; ++x) {
      const int bit = x / kPatternBand;
      const std::uint8_t v = bit < kPatternBits && ((index >> bit) & 1) ? 255 : 0;
      row[3 * x] = row[3 * x + 1] = row[3 * x + 2] = v;
    }
  }
}

int readPattern(const ImageRgb8& image) {
  if (image.width < kPatternBits * kPatternBand) return -1;
  int value = 0;
  const int y = image.height / 2;
  for (int bit = 0; bit < kPatternBits; ++bit) {
    const int x = bit * kPatternBand + kPatternBand / 2;
    const int v = image.row(y)[3 * x + 1];
    if (v > 96 && v < 160) return -1;  // neither black nor white: not our pattern
    if (v >= 160) value |= 1 << bit;
  }
  return value;
}

std::uint64_t pixelHash(const ImageRgb8& image) {
  std::uint64_t h = 1469598103934665603ull ^ (std::uint64_t(image.width) << 32 | image.height);
  for (const auto b : image.pixels) h = (h ^ b) * 1099511628211ull;
  return h;
}

}  // namespace s4d::test
