#include "core/export/overlay_video_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/video/video_reader.h"
#include "core/video/video_writer.h"

namespace s4d {
namespace {

// COCO-17 limbs (keypoint index pairs).
constexpr std::array<std::array<int, 2>, 19> kCocoLimbs{{{15, 13},
                                                         {13, 11},
                                                         {16, 14},
                                                         {14, 12},
                                                         {11, 12},
                                                         {5, 11},
                                                         {6, 12},
                                                         {5, 6},
                                                         {5, 7},
                                                         {6, 8},
                                                         {7, 9},
                                                         {8, 10},
                                                         {1, 2},
                                                         {0, 1},
                                                         {0, 2},
                                                         {1, 3},
                                                         {2, 4},
                                                         {3, 5},
                                                         {4, 6}}};

cv::Scalar trackColour(int id) {
  const int h = (id * 47) % 180;  // distinct hues for neighbouring IDs
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 220, 255)), rgb;
  cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
  const auto c = rgb.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

// Near red to far blue.
cv::Vec3b depthColour(double depth, double maxDepth) {
  const double f = std::clamp(depth / maxDepth, 0.0, 1.0);
  return {static_cast<uchar>(255 * (1 - f)), static_cast<uchar>(255 * (1 - std::abs(2 * f - 1))),
          static_cast<uchar>(255 * f)};
}

std::vector<std::array<int, 2>> uniqueEdges(const FaceMatrix& faces) {
  std::set<std::array<int, 2>> edges;
  for (int f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = faces(f, k), b = faces(f, (k + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return {edges.begin(), edges.end()};
}

class OverlayPainter {
 public:
  OverlayPainter(const ExportInputs& in, const BodyModel& model, const OverlayVideoOptions& o)
      : in_(in),
        model_(model),
        o_(o),
        edges_(uniqueEdges(model.faces())),
        shaped_(shapeBody(model, in.motion.motion.betas)) {}

  void paint(int frame, cv::Mat& img) {
    const auto& rf = in_.labels.rgbFrames;
    if (rf && std::size_t(frame) < rf->lidarTstamps.size() && in_.camera) {
      const double t = rf->lidarTstamps[std::size_t(frame)];
      const auto camPose = cameraPoseAt(in_, t);
      const int k = labelFrameAt(in_, t);
      if (camPose && k >= 0) {
        Eigen::Isometry3d w2c(*camPose);
        if (o_.drawPoints) drawPoints(k, w2c, img);
        if (o_.drawMesh) drawMesh(k, w2c, img);
      }
      if (o_.drawSkeletons && std::size_t(frame) < rf->skel2d.size() && rf->skel2d[frame])
        drawSkeleton(*rf->skel2d[frame], img);
    }
    if (o_.drawBoxes) drawBoxes(frame, img);
  }

 private:
  void drawPoints(int k, const Eigen::Isometry3d& w2c, cv::Mat& img) {
    const auto f = in_.labels.frameNum[std::size_t(k)];
    if (f < 0 || std::size_t(f) >= in_.sequence->lidarFrameCount()) return;
    const auto cloud = in_.sequence->lidarFrame(std::size_t(f));
    const auto stride = std::size_t(std::max(1, o_.pointStride));
    for (std::size_t i = 0; i < cloud->size(); i += stride) {
      const Eigen::Vector3d pc = w2c * cloud->xyz[i].cast<double>();
      const auto uv = projectCameraPoint(*in_.camera, pc);
      if (!uv) continue;
      const int u = int(std::lround(uv->x())), v = int(std::lround(uv->y()));
      if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) continue;
      img.at<cv::Vec3b>(v, u) = depthColour(pc.z(), o_.maxDepth);
    }
  }

  void drawMesh(int k, const Eigen::Isometry3d& w2c, cv::Mat& img) {
    if (k != meshFrame_) {  // consecutive video frames share a LiDAR frame
      const auto& m = in_.motion.motion;
      const BodyFrame body = evaluateFrame(model_, shaped_, m.poses[k], m.trans[k], true);
      projected_.assign(std::size_t(body.vertices.rows()), std::nullopt);
      for (int v = 0; v < body.vertices.rows(); ++v) {
        projected_[std::size_t(v)] =
            projectWorldPoint(*in_.camera, w2c, body.vertices.row(v).transpose());
      }
      meshFrame_ = k;
    }
    const cv::Rect bounds(-img.cols, -img.rows, 3 * img.cols, 3 * img.rows);
    for (const auto& [a, b] : edges_) {
      const auto& pa = projected_[std::size_t(a)];
      const auto& pb = projected_[std::size_t(b)];
      if (!pa || !pb) continue;
      const cv::Point p1(int(pa->x()), int(pa->y())), p2(int(pb->x()), int(pb->y()));
      if (!bounds.contains(p1) || !bounds.contains(p2)) continue;  // distortion blows up
      cv::line(img, p1, p2, cv::Scalar(240, 240, 240), 1, cv::LINE_8);
    }
  }

  static void drawSkeleton(const CocoSkeleton& s, cv::Mat& img) {
    for (const auto& [a, b] : kCocoLimbs) {
      if (s[a].confidence <= 0 || s[b].confidence <= 0) continue;
      cv::line(img, cv::Point2d(s[a].x, s[a].y), cv::Point2d(s[b].x, s[b].y), cv::Scalar(0, 255, 0),
               2, cv::LINE_AA);
    }
    for (const auto& p : s) {
      if (p.confidence > 0) cv::circle(img, cv::Point2d(p.x, p.y), 3, cv::Scalar(255, 255, 0), -1);
    }
  }

  void drawBoxes(int frame, cv::Mat& img) {
    const auto first = std::lower_bound(in_.tracks.begin(), in_.tracks.end(), frame,
                                        [](const Detection& d, int f) { return d.frame < f; });
    for (auto it = first; it != in_.tracks.end() && it->frame == frame; ++it) {
      const cv::Scalar c = trackColour(it->trackId);
      const bool performer = in_.performerTrack && *in_.performerTrack == it->trackId;
      cv::rectangle(img, cv::Point2d(it->box.x1, it->box.y1), cv::Point2d(it->box.x2, it->box.y2),
                    c, performer ? 3 : 1);
      cv::putText(img, std::to_string(it->trackId), cv::Point2d(it->box.x1, it->box.y1 - 3),
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, c, 1, cv::LINE_AA);
    }
  }

  const ExportInputs& in_;
  const BodyModel& model_;
  const OverlayVideoOptions& o_;
  std::vector<std::array<int, 2>> edges_;
  ShapedBody shaped_;
  int meshFrame_ = -1;
  std::vector<std::optional<Eigen::Vector2d>> projected_;
};

}  // namespace

OverlayVideoSummary exportOverlayVideo(const ExportInputs& in, const BodyModel& model,
                                       const std::filesystem::path& path,
                                       const OverlayVideoOptions& options, JobContext& job) {
  if (options.pointStride < 1) throw InvalidArgument("overlay video: pointStride must be >= 1");
  const auto& videoPath = in.sequence->layout().video;
  if (videoPath.empty()) throw FormatError(in.sequence->layout().root.string(), "no video");
  VideoReader reader(videoPath);
  const VideoInfo& info = reader.info();
  int frames = info.frameCount;
  if (options.maxFrames >= 0) frames = std::min(frames, options.maxFrames);
  VideoWriterOptions wo;
  wo.width = info.width & ~1;  // 4:2:0 needs even sizes: drop an odd last column / row
  wo.height = info.height & ~1;
  wo.fpsNum = int(std::lround((info.fps > 0 ? info.fps : 30.0) * 1000));
  wo.fpsDen = 1000;
  wo.crf = options.crf;
  wo.preset = options.preset;
  VideoWriter writer(path, wo);
  OverlayPainter painter(in, model, options);
  ImageRgb8 out(wo.width, wo.height);
  for (int j = 0; j < frames; ++j) {
    job.throwIfCancelled();
    ImageRgb8 src = reader.nextFrame();
    cv::Mat img(src.height, src.width, CV_8UC3, src.pixels.data());
    painter.paint(j, img);
    for (int y = 0; y < wo.height; ++y) std::copy_n(src.row(y), 3 * wo.width, out.row(y));
    writer.write(out);
    job.reportProgress(double(j + 1) / std::max(1, frames), "overlay video");
  }
  writer.close();
  return {writer.framesWritten(), writer.encoderName()};
}

}  // namespace s4d
