#include "core/pointcloud/lidar_frame_folder.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "core/base/error.h"

namespace s4d {
namespace {

bool allDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Days since 1970-01-01 of a proleptic Gregorian date (civil-from-days, inverted).
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

std::optional<double> parseDateTime(std::string_view s) {
  // YYYY-MM-DD-HH-MM-SS[-mmm] with '-' or '_' between parts.
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == '-' || s[i] == '_') {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  if (parts.size() != 6 && parts.size() != 7) return std::nullopt;
  std::int64_t v[7] = {0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!allDigits(parts[i])) return std::nullopt;
    std::from_chars(parts[i].data(), parts[i].data() + parts[i].size(), v[i]);
  }
  if (parts[0].size() != 4 || v[1] < 1 || v[1] > 12 || v[2] < 1 || v[2] > 31 || v[3] > 23 ||
      v[4] > 59 || v[5] > 60)
    return std::nullopt;
  double frac = 0;
  if (parts.size() == 7) {
    frac = static_cast<double>(v[6]);
    for (std::size_t k = 0; k < parts[6].size(); ++k) frac /= 10;
  }
  const std::int64_t days = daysFromCivil(v[0], unsigned(v[1]), unsigned(v[2]));
  return static_cast<double>(days * 86400 + v[3] * 3600 + v[4] * 60 + v[5]) + frac;
}

}  // namespace

std::optional<double> parseFrameTime(std::string_view stem) {
  if (allDigits(stem)) {
    double v = 0;
    std::from_chars(stem.data(), stem.data() + stem.size(), v);
    return v;
  }
  const std::size_t sep = stem.find_first_of("._");
  if (sep != std::string_view::npos && allDigits(stem.substr(0, sep)) &&
      allDigits(stem.substr(sep + 1))) {
    std::string s(stem);
    s[sep] = '.';
    double v = 0;
    std::from_chars(s.data(), s.data() + s.size(), v);
    return v;
  }
  return parseDateTime(stem);
}

std::string frameFileName(double timeSeconds) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f", timeSeconds);
  std::string name(buf);
  std::replace(name.begin(), name.end(), '.', '_');
  return name + ".pcd";
}

std::filesystem::path writeLidarFrame(const std::filesystem::path& dir, double timeSeconds,
                                      const PointCloud& cloud, const PcdWriteOptions& options) {
  const std::filesystem::path path = dir / frameFileName(timeSeconds);
  writePcd(path, cloud, options);
  return path;
}

LidarFrameFolder::LidarFrameFolder(const std::filesystem::path& dir,
                                   LidarFrameFolderOptions options)
    : dir_(dir), options_(options) {
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) throw FormatError(dir.string(), "cannot list LiDAR frame folder: " + ec.message());
  for (const auto& e : it) {
    // d_type from the directory read: no stat per file.
    if (e.is_directory(ec)) continue;
    const std::filesystem::path& p = e.path();
    if (p.extension() != ".pcd") continue;
    if (const auto t = parseFrameTime(p.stem().string())) {
      frames_.push_back({*t, p});
    } else {
      skipped_.push_back(p.filename().string());
    }
  }
  std::sort(frames_.begin(), frames_.end(), [](const LidarFrameEntry& a, const LidarFrameEntry& b) {
    return a.time != b.time ? a.time < b.time : a.path.filename() < b.path.filename();
  });
  std::sort(skipped_.begin(), skipped_.end());
  const PcdReadOptions read = options_.read;
  cache_ = std::make_unique<FrameCache>(options_.cacheBytes, [this, read](std::size_t i) {
    return std::make_shared<const PointCloud>(readPcd(frames_.at(i).path, read).cloud);
  });
}

std::vector<std::filesystem::path> LidarFrameFolder::paths() const {
  std::vector<std::filesystem::path> out;
  out.reserve(frames_.size());
  for (const auto& e : frames_) out.push_back(e.path);
  return out;
}

std::size_t LidarFrameFolder::nearestIndex(double t) const {
  if (frames_.empty()) throw InvalidArgument("LiDAR frame folder " + dir_.string() + " is empty");
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), t,
                                   [](const LidarFrameEntry& e, double v) { return e.time < v; });
  if (it == frames_.begin()) return 0;
  if (it == frames_.end()) return frames_.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - frames_.begin());
  return (t - frames_[hi - 1].time <= it->time - t) ? hi - 1 : hi;
}

std::shared_ptr<const PointCloud> LidarFrameFolder::frame(std::size_t index) const {
  if (index >= frames_.size())
    throw InvalidArgument("frame index " + std::to_string(index) + " out of range (" +
                          std::to_string(frames_.size()) + " frames)");
  return cache_->get(index);
}

}  // namespace s4d
