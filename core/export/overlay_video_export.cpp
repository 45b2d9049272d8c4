#include "core/export/overlay_video_export.h"

#include <algorithm>
#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/overlay/overlay_sources.h"
#include "core/pipeline/video_overlay.h"
#include "core/video/video_reader.h"
#include "core/video/video_writer.h"

namespace s4d {

struct OverlayVideoFrames::Impl {
  const ExportInputs& in;
  OverlayVideoOptions options;
  overlay::OverlayInputs overlay;
  std::shared_ptr<const overlay::TrackBoxes> trackBoxes;
};

OverlayVideoFrames::OverlayVideoFrames(const ExportInputs& in, const BodyModel& model,
                                       const OverlayVideoOptions& options)
    : impl_(new Impl{in, options, {}, nullptr}) {
  const Sequence& seq = *in.sequence;
  overlay::OverlayInputs& o = impl_->overlay;
  // The caller's model, not owned (it outlives this object).
  const std::shared_ptr<const BodyModel> body(std::shared_ptr<const BodyModel>(), &model);
  o = overlay::loadOverlayInputs(pipeline::overlayFilesOf(seq.layout()), seq.lidarTrajectory(),
                                 seq.lidarFrameCount(), &in.labels, body);
  // The export draws the current motion (accepted fits over the IMU): same rows, same betas
  // as the labels' motion the inputs shaped the body for, so only the motion is replaced.
  o.performerMotion = in.motion.motion;
  // The project's edited tracks replace the sequence's detection files, as in the studio.
  if (in.project && in.tracksSource == in.project->file().string())
    impl_->trackBoxes = pipeline::overlayTrackBoxes(in.tracks, in.performerTrack);
}

OverlayVideoFrames::~OverlayVideoFrames() = default;

overlay::FrameOverlay OverlayVideoFrames::frame(int videoFrame, int lidarFrame) const {
  const Impl& m = *impl_;
  overlay::OverlayRequest r;
  r.videoFrame = videoFrame;
  r.lidarFrame = lidarFrame;
  r.layers.boxes = m.options.drawBoxes;
  r.layers.skeletons = m.options.drawSkeletons;
  r.layers.lidarPoints = m.options.drawPoints;
  r.layers.mesh = m.options.drawMesh;
  r.camera = m.in.camera;
  r.lidarToCamera = m.in.lidarToCamera;
  r.trackBoxes = m.trackBoxes.get();
  std::shared_ptr<const PointCloud> cloud;
  if (r.layers.lidarPoints && lidarFrame >= 0 &&
      static_cast<std::size_t>(lidarFrame) < m.in.sequence->lidarFrameCount() &&
      m.in.sequence->hasLidarFrame(static_cast<std::size_t>(lidarFrame))) {  // a gap: no points
    cloud = m.in.sequence->lidarFrame(static_cast<std::size_t>(lidarFrame));
    if (m.options.pointStride > 1) {
      auto thinned = std::make_shared<PointCloud>();
      for (std::size_t i = 0; i < cloud->xyz.size(); i += std::size_t(m.options.pointStride))
        thinned->xyz.push_back(cloud->xyz[i]);
      cloud = std::move(thinned);
    }
    r.lidarCloud = cloud.get();
  }
  return overlay::buildFrameOverlay(m.overlay, r);
}

namespace {

cv::Scalar colour(const overlay::Rgb& c) {
  return {double(c.r), double(c.g), double(c.b)};
}

void drawPoints(const std::vector<overlay::ColouredPoint>& points, cv::Mat& img) {
  for (const auto& p : points) {
    const int u = int(p.pixel.x()), v = int(p.pixel.y());
    if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) continue;
    img.at<cv::Vec3b>(v, u) = {p.colour.r, p.colour.g, p.colour.b};
  }
}

void drawSegments(const std::vector<overlay::Segment2d>& segments, int width, cv::Mat& img) {
  for (const auto& s : segments)
    cv::line(img, cv::Point2f(s.a.x(), s.a.y()), cv::Point2f(s.b.x(), s.b.y()), colour(s.colour),
             width, cv::LINE_AA);
}

// The video pane's drawing order: points under the mesh, boxes and skeletons on top.
void paint(const overlay::FrameOverlay& f, cv::Mat& img) {
  drawPoints(f.lidarPoints, img);
  drawPoints(f.performerPoints, img);
  drawSegments(f.meshEdges, 1, img);
  for (const auto& b : f.boxes) {
    cv::rectangle(img, cv::Point2d(b.box.x1, b.box.y1), cv::Point2d(b.box.x2, b.box.y2),
                  colour(b.colour), b.performer ? 3 : 1);
    if (b.trackId >= 0)
      cv::putText(img, std::to_string(b.trackId), cv::Point2d(b.box.x1, b.box.y1 - 3),
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, colour(b.colour), 1, cv::LINE_AA);
  }
  drawSegments(f.skeletonBones, 2, img);
  for (const auto& k : f.keypoints)
    cv::circle(img, cv::Point2f(k.pixel.x(), k.pixel.y()), 3, colour(k.colour), -1, cv::LINE_AA);
}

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
  const OverlayVideoFrames overlays(in, model, options);
  const auto& lidarTimes = in.sequence->lidarTimes();
  const double tolerance = pipeline::lidarPairingTolerance(lidarTimes);
  OverlayVideoSummary summary;
  ImageRgb8 out(wo.width, wo.height);
  for (int j = 0; j < frames; ++j) {
    job.throwIfCancelled();
    ImageRgb8 src = reader.nextFrame();
    cv::Mat img(src.height, src.width, CV_8UC3, src.pixels.data());
    const int lidarFrame = pipeline::lidarFrameOfVideoFrame(reader.index(), in.clocks.video.model,
                                                            lidarTimes, j, tolerance);
    summary.framesWithLidar += lidarFrame >= 0 ? 1 : 0;
    paint(overlays.frame(j, lidarFrame), img);
    for (int y = 0; y < wo.height; ++y) std::copy_n(src.row(y), 3 * wo.width, out.row(y));
    writer.write(out);
    job.reportProgress(double(j + 1) / std::max(1, frames), "overlay video");
  }
  writer.close();
  summary.frames = writer.framesWritten();
  summary.encoder = writer.encoderName();
  return summary;
}

}  // namespace s4d
