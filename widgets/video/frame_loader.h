#pragma once
// Decodes video frames on a worker thread so the GUI thread never waits for FFmpeg; only
// the newest request is served (see LatestRequestWorker). Results arrive as queued signals.

#include <QImage>
#include <QObject>
#include <functional>
#include <memory>

#include "core/model/image.h"

namespace s4d::ui {

class LatestRequestWorker;

class FrameLoader : public QObject {
  Q_OBJECT
 public:
  // decode(index) returns the frame or throws; it runs on the worker thread only.
  using DecodeFn = std::function<ImageRgb8(int index)>;

  explicit FrameLoader(QObject* parent = nullptr);
  ~FrameLoader() override;

  void setDecoder(DecodeFn decode);
  void request(int index);
  void waitIdle();

  static QImage toQImage(ImageRgb8 image);

 signals:
  void frameReady(int index, QImage image);
  void frameFailed(int index, QString message);

 private:
  std::unique_ptr<LatestRequestWorker> worker_;
};

}  // namespace s4d::ui
