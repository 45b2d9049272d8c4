#include "openpose_reader.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <algorithm>
#include <cmath>

namespace s4d::openpose {
namespace {

// OpenPose frame files are a few kB; anything this big is not one.
constexpr qint64 kMaxFileBytes = 64ll << 20;

// COCO-17 joint j comes from OpenPose joint kFrom[j].
constexpr int kFromBody25[plugin::kCocoJointCount] = {0, 16, 15, 18, 17, 5,  2,  6, 3,
                                                      7, 4,  12, 9,  13, 10, 14, 11};
constexpr int kFromCoco18[plugin::kCocoJointCount] = {0, 15, 14, 17, 16, 5, 2,  6, 3,
                                                      7, 4,  11, 8,  12, 9, 13, 10};

[[noreturn]] void fail(const QString& file, const QString& problem) {
  throw plugin::PluginError((file + ": " + problem).toStdString());
}

}  // namespace

int frameOfFileName(const QString& path) {
  const QString base = QFileInfo(path).completeBaseName();
  static const QRegularExpression digits(QStringLiteral("(\\d+)(?:_keypoints)?$"));
  const auto match = digits.match(base);
  bool ok = false;
  const int frame = match.hasMatch() ? match.captured(1).toInt(&ok) : -1;
  if (!ok)
    fail(path, QStringLiteral(
                   "no frame number in the file name (expected <name>_<frame>_keypoints.json)"));
  return frame;
}

FrameFileResult readFrameFile(const QString& path, int frame) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly))
    fail(path, QStringLiteral("cannot open: ") + file.errorString());
  if (file.size() > kMaxFileBytes)
    fail(path, QStringLiteral("%1 bytes: too big for an OpenPose frame file").arg(file.size()));
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(file.readAll(), &parseError);
  if (parseError.error != QJsonParseError::NoError) {
    fail(path, QStringLiteral("not JSON (%1 at byte %2)")
                   .arg(parseError.errorString())
                   .arg(parseError.offset));
  }
  if (!doc.isObject() || !doc.object().value("people").isArray())
    fail(path, QStringLiteral("no \"people\" list"));
  FrameFileResult result;
  bool layoutKnown = false;
  const QJsonArray people = doc.object().value("people").toArray();
  for (qsizetype i = 0; i < people.size(); ++i) {
    const QString where = QStringLiteral("people[%1]").arg(i);
    const QJsonObject person = people[i].toObject();
    const QJsonValue kp = person.value("pose_keypoints_2d");
    if (!kp.isArray()) fail(path, where + ".pose_keypoints_2d: missing or not a list");
    const QJsonArray values = kp.toArray();
    if (values.isEmpty()) continue;  // OpenPose leaves it empty when the body net is off
    BodyLayout layout;
    if (values.size() == 75)
      layout = BodyLayout::Body25;
    else if (values.size() == 54)
      layout = BodyLayout::Coco18;
    else
      fail(path,
           where + QStringLiteral(
                       ".pose_keypoints_2d: %1 numbers, expected 75 (BODY_25) or 54 (COCO-18)")
                       .arg(values.size()));
    if (layoutKnown && layout != result.layout)
      fail(path, where + ": people use different body layouts");
    result.layout = layout;
    layoutKnown = true;
    const int* from = layout == BodyLayout::Body25 ? kFromBody25 : kFromCoco18;

    plugin::PersonDetection d;
    d.frame = frame;
    d.hasKeypoints = true;
    double sum = 0;
    int found = 0;
    d.x1 = d.y1 = INFINITY;
    d.x2 = d.y2 = -INFINITY;
    for (int j = 0; j < plugin::kCocoJointCount; ++j) {
      const int k = from[j] * 3;
      for (int c = 0; c < 3; ++c) {
        if (!values[k + c].isDouble() || !std::isfinite(values[k + c].toDouble())) {
          fail(path,
               where +
                   QStringLiteral(".pose_keypoints_2d[%1]: expected a finite number").arg(k + c));
        }
      }
      const double x = values[k].toDouble(), y = values[k + 1].toDouble(),
                   conf = values[k + 2].toDouble();
      if (conf <= 0) continue;
      d.keypoints[j] = {x, y, conf};
      sum += conf;
      ++found;
      d.x1 = std::min(d.x1, x), d.y1 = std::min(d.y1, y);
      d.x2 = std::max(d.x2, x), d.y2 = std::max(d.y2, y);
    }
    if (found == 0) continue;
    d.score = sum / found;
    const QJsonArray id = person.value("person_id").toArray();
    if (!id.isEmpty() && id[0].isDouble() && id[0].toDouble() >= 0) d.trackId = id[0].toInt();
    result.people.push_back(d);
  }
  return result;
}

FolderResult readOpenPose(const QString& input) {
  const QFileInfo info(input);
  if (!info.exists()) fail(input, QStringLiteral("no such file or folder"));
  QStringList files;
  if (info.isDir()) {
    const QDir dir(input);
    QStringList names = dir.entryList({"*_keypoints.json"}, QDir::Files, QDir::Name);
    if (names.isEmpty()) names = dir.entryList({"*.json"}, QDir::Files, QDir::Name);
    for (const QString& n : names) files << dir.filePath(n);
    if (files.isEmpty())
      fail(input, QStringLiteral("no OpenPose JSON files (*_keypoints.json) in the folder"));
  } else {
    files << input;
  }
  struct Frame {
    int frame;
    FrameFileResult result;
  };
  std::vector<Frame> frames;
  frames.reserve(files.size());
  for (const QString& f : files) {
    const int frame = frameOfFileName(f);
    frames.push_back({frame, readFrameFile(f, frame)});
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const Frame& a, const Frame& b) { return a.frame < b.frame; });
  FolderResult out;
  out.files = static_cast<int>(files.size());
  for (auto& f : frames) {
    if (f.result.people.empty()) continue;
    (f.result.layout == BodyLayout::Body25 ? out.body25Files : out.coco18Files)++;
    out.detections.insert(out.detections.end(), f.result.people.begin(), f.result.people.end());
  }
  return out;
}

}  // namespace s4d::openpose
