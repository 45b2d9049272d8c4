#include "core/formats/trajectory_io.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"
#include "core/base/log.h"
#include "core/formats/text_lines.h"

namespace s4d {

namespace {

// Counts quaternions that needed more than a rounding-level normalization, so the file
// gets one warning instead of one per line.
struct NormWarnings {
  int count = 0;
  int firstLine = 0;
  double worst = 0.0;
  void report(const std::string& file) const {
    if (count > 0)
      log::warning(file, ": ", count, " quaternion(s) were far from unit length (first on line ",
                   firstLine, ", worst norm error ", worst, "); normalized");
  }
};

// Parses every token of a data line as a finite number; errors name the column (1-based).
void parseNumbers(const text::LineCursor& cursor, const std::vector<std::string_view>& tokens,
                  std::size_t first, double* out) {
  for (std::size_t i = first; i < tokens.size(); ++i) {
    double v = 0;
    if (!text::parseDouble(tokens[i], v))
      cursor.fail("column " + std::to_string(i + 1) + " ('" + std::string(tokens[i]) +
                  "') is not a number");
    if (!std::isfinite(v))
      cursor.fail("column " + std::to_string(i + 1) + " is not finite ('" + std::string(tokens[i]) +
                  "')");
    out[i - first] = v;
  }
}

// Calls `onLine(cursor, tokens)` for every line that is neither blank nor a '#' comment,
// after checking that it has `columns` tokens.
template <typename OnLine>
void forEachDataLine(const std::filesystem::path& path, std::size_t columns, const char* layout,
                     OnLine&& onLine) {
  const std::string content = text::readTextFile(path);
  text::LineCursor cursor(content, path.string());
  std::vector<std::string_view> tokens;
  std::string_view line;
  while (cursor.next(line)) {
    if (text::isBlankOrComment(line, '#')) continue;
    text::splitWhitespace(line, tokens);
    if (tokens.size() != columns)
      cursor.fail("expected " + std::to_string(columns) + " values (" + layout + "), found " +
                  std::to_string(tokens.size()));
    onLine(cursor, tokens);
  }
}

Eigen::Quaterniond quaternionFromXyzw(const text::LineCursor& cursor, const double* xyzw,
                                      const TrajectoryReadOptions& options, NormWarnings& warn) {
  Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
  const double norm = q.norm();
  if (!(norm > 1e-12)) cursor.fail("quaternion has zero length");
  const double error = std::abs(norm - 1.0);
  if (error > options.unitNormTolerance) {
    if (warn.count++ == 0) warn.firstLine = cursor.lineNumber();
    warn.worst = std::max(warn.worst, error);
  }
  q.coeffs() /= norm;
  return q;
}

// Row-major 3x4 [R | t] into a pose; R is projected onto the nearest rotation.
void poseFromRowMajor34(const text::LineCursor& cursor, const double* v,
                        const TrajectoryReadOptions& options, TimedPose& pose) {
  Eigen::Matrix3d m;
  m << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  pose.translation = Eigen::Vector3d(v[3], v[7], v[11]);
  const double deviation = (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > options.rotationTolerance)
    cursor.fail("the 3x3 part is not a rotation (R^T R differs from identity by " +
                std::to_string(deviation) + ")");
  if (m.determinant() <= 0) cursor.fail("the 3x3 part is a reflection (determinant <= 0)");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  pose.rotation = Eigen::Quaterniond(r).normalized();
}

void appendRowMajor34(std::string& out, const TimedPose& pose, int decimals) {
  const Eigen::Matrix3d r = pose.rotation.normalized().toRotationMatrix();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      text::appendFixed(out, r(row, col), decimals);
      out.push_back(' ');
    }
    text::appendFixed(out, pose.translation[row], decimals);
    out.push_back(row < 2 ? ' ' : '\n');
  }
}

// Days from 1970-01-01 to the given proleptic Gregorian date (era-based arithmetic, exact
// for every year).
std::int64_t daysFromCivil(std::int64_t year, int month, int day) {
  year -= month <= 2 ? 1 : 0;
  const std::int64_t era = (year >= 0 ? year : year - 399) / 400;
  const std::int64_t yearOfEra = year - era * 400;
  const int shiftedMonth = month > 2 ? month - 3 : month + 9;
  const std::int64_t dayOfYear = (153 * shiftedMonth + 2) / 5 + day - 1;
  const std::int64_t dayOfEra = yearOfEra * 365 + yearOfEra / 4 - yearOfEra / 100 + dayOfYear;
  return era * 146097 + dayOfEra - 719468;
}

bool isLeap(std::int64_t y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

}  // namespace

bool parseCaptureTime(std::string_view textIn, double& unixSeconds) {
  // Digit groups split by single separators: Y M D h m s [fraction].
  std::array<std::string_view, 7> groups;
  std::size_t count = 0, i = 0;
  const std::string_view s = text::trim(textIn);
  while (i < s.size()) {
    const std::size_t start = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    if (i == start || count == groups.size()) return false;
    groups[count++] = s.substr(start, i - start);
    if (i == s.size()) break;
    const char sep = s[i];
    if (sep != '-' && sep != '_' && sep != ':' && sep != '.' && sep != ' ' && sep != 'T')
      return false;
    if (++i == s.size()) return false;
  }
  if (count < 6 || groups[0].size() != 4) return false;
  std::array<std::int64_t, 6> v{};
  for (std::size_t g = 0; g < 6; ++g)
    if (!text::parseInt64(groups[g], v[g])) return false;
  static constexpr int kDaysInMonth[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (v[1] < 1 || v[1] > 12) return false;
  const int monthDays = kDaysInMonth[v[1] - 1] + (v[1] == 2 && isLeap(v[0]) ? 1 : 0);
  if (v[2] < 1 || v[2] > monthDays || v[3] > 23 || v[4] > 59 || v[5] > 60) return false;
  double fraction = 0;
  if (count == 7) {
    std::int64_t digits = 0;
    if (groups[6].size() > 9 || !text::parseInt64(groups[6], digits)) return false;
    fraction = static_cast<double>(digits) / std::pow(10.0, static_cast<double>(groups[6].size()));
  }
  const std::int64_t days = daysFromCivil(v[0], static_cast<int>(v[1]), static_cast<int>(v[2]));
  unixSeconds = static_cast<double>(days * 86400 + v[3] * 3600 + v[4] * 60 + v[5]) + fraction;
  return true;
}

Trajectory readSloperTrajectory(const std::filesystem::path& path,
                                const TrajectoryReadOptions& options) {
  Trajectory out;
  NormWarnings warn;
  forEachDataLine(path, 9, "frame_id x y z qx qy qz qw timestamp",
                  [&](const text::LineCursor& cursor, const std::vector<std::string_view>& t) {
                    double v[9];
                    parseNumbers(cursor, t, 0, v);
                    if (v[0] != std::floor(v[0]) || std::abs(v[0]) > 2e9)
                      cursor.fail("frame_id ('" + std::string(t[0]) + "') is not an integer");
                    TimedPose pose;
                    pose.frameId = static_cast<int>(v[0]);
                    pose.translation = Eigen::Vector3d(v[1], v[2], v[3]);
                    pose.rotation = quaternionFromXyzw(cursor, v + 4, options, warn);
                    pose.time = v[8];
                    out.push_back(pose);
                  });
  warn.report(path.string());
  return out;
}

void writeSloperTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::string out;
  out.reserve(trajectory.size() * 96);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const TimedPose& p = trajectory[i];
    text::appendInt(out, p.frameId >= 0 ? p.frameId : static_cast<std::int64_t>(i));
    const Eigen::Quaterniond q = p.rotation.normalized();
    for (double v :
         {p.translation.x(), p.translation.y(), p.translation.z(), q.x(), q.y(), q.z(), q.w()}) {
      out.push_back(' ');
      text::appendFixed(out, v, 6);
    }
    out.push_back(' ');
    text::appendFixed(out, p.time, 3);
    out.push_back('\n');
  }
  writeFileAtomic(path, out);
}

Trajectory readTumTrajectory(const std::filesystem::path& path,
                             const TrajectoryReadOptions& options) {
  Trajectory out;
  NormWarnings warn;
  forEachDataLine(path, 8, "timestamp tx ty tz qx qy qz qw",
                  [&](const text::LineCursor& cursor, const std::vector<std::string_view>& t) {
                    double v[8];
                    parseNumbers(cursor, t, 0, v);
                    TimedPose pose;
                    pose.time = v[0];
                    pose.translation = Eigen::Vector3d(v[1], v[2], v[3]);
                    pose.rotation = quaternionFromXyzw(cursor, v + 4, options, warn);
                    out.push_back(pose);
                  });
  warn.report(path.string());
  return out;
}

void writeTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                        const TrajectoryWriteOptions& options) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  out.reserve(trajectory.size() * 120);
  for (const TimedPose& p : trajectory) {
    text::appendFixed(out, p.time, options.timeDecimals);
    const Eigen::Quaterniond q = p.rotation.normalized();
    for (double v :
         {p.translation.x(), p.translation.y(), p.translation.z(), q.x(), q.y(), q.z(), q.w()}) {
      out.push_back(' ');
      text::appendFixed(out, v, options.valueDecimals);
    }
    out.push_back('\n');
  }
  writeFileAtomic(path, out);
}

Trajectory readKittiTrajectory(const std::filesystem::path& path,
                               const TrajectoryReadOptions& options) {
  Trajectory out;
  forEachDataLine(path, 12, "row-major 3x4 pose",
                  [&](const text::LineCursor& cursor, const std::vector<std::string_view>& t) {
                    double v[12];
                    parseNumbers(cursor, t, 0, v);
                    TimedPose pose;
                    poseFromRowMajor34(cursor, v, options, pose);
                    const auto index = static_cast<double>(out.size());
                    pose.frameId = static_cast<int>(out.size());
                    pose.time = options.kittiRateHz > 0
                                    ? options.kittiStartTime + index / options.kittiRateHz
                                    : index;
                    out.push_back(pose);
                  });
  return out;
}

void writeKittiTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                          const TrajectoryWriteOptions& options) {
  std::string out;
  out.reserve(trajectory.size() * 12 * (options.valueDecimals + 6));
  for (const TimedPose& p : trajectory) appendRowMajor34(out, p, options.valueDecimals);
  writeFileAtomic(path, out);
}

Trajectory readCaptureTimePoses(const std::filesystem::path& path,
                                const TrajectoryReadOptions& options) {
  Trajectory out;
  forEachDataLine(path, 13, "capture-time r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz",
                  [&](const text::LineCursor& cursor, const std::vector<std::string_view>& t) {
                    TimedPose pose;
                    if (!parseCaptureTime(t[0], pose.time))
                      cursor.fail("column 1 ('" + std::string(t[0]) +
                                  "') is not a capture time like 2021-10-26-16-21-29-468");
                    double v[12];
                    parseNumbers(cursor, t, 1, v);
                    poseFromRowMajor34(cursor, v, options, pose);
                    pose.frameId = static_cast<int>(out.size());
                    out.push_back(pose);
                  });
  return out;
}

TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& path) {
  // Only the first data line matters: stream it instead of loading the whole file.
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::string raw;
  std::vector<std::string_view> tokens;
  int lineNumber = 0;
  while (std::getline(in, raw)) {
    ++lineNumber;
    if (raw.size() > limits::kMaxTextLineBytes)
      throw FormatError(path.string(), "line " + std::to_string(lineNumber) + " is too long");
    if (text::isBlankOrComment(raw, '#')) continue;
    text::splitWhitespace(raw, tokens);
    std::int64_t frameId = 0;
    double time = 0;
    if (tokens.size() == 9 && text::parseInt64(tokens[0], frameId))
      return TrajectoryFormat::Sloper4d;
    if (tokens.size() == 8) return TrajectoryFormat::Tum;
    if (tokens.size() == 12) return TrajectoryFormat::Kitti;
    if (tokens.size() == 13 && parseCaptureTime(tokens[0], time))
      return TrajectoryFormat::CaptureTimePose;
    throw FormatError(path.string(),
                      "line " + std::to_string(lineNumber) + ": not a known trajectory layout (" +
                          std::to_string(tokens.size()) +
                          " columns; expected SLOPER4D 9, TUM 8, KITTI 12 or capture-time 13)");
  }
  throw FormatError(path.string(), "no trajectory lines (empty or only comments)");
}

Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                          const TrajectoryReadOptions& options) {
  switch (format) {
    case TrajectoryFormat::Sloper4d:
      return readSloperTrajectory(path, options);
    case TrajectoryFormat::Tum:
      return readTumTrajectory(path, options);
    case TrajectoryFormat::Kitti:
      return readKittiTrajectory(path, options);
    case TrajectoryFormat::CaptureTimePose:
      return readCaptureTimePoses(path, options);
  }
  throw InvalidArgument("unknown trajectory format");
}

}  // namespace s4d
