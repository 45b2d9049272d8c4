#include "widgets/video/frame_loader.h"

#include <exception>

#include "widgets/common/latest_request_worker.h"

namespace s4d::ui {

FrameLoader::FrameLoader(QObject* parent)
    : QObject(parent), worker_(std::make_unique<LatestRequestWorker>()) {}

FrameLoader::~FrameLoader() { worker_.reset(); }

void FrameLoader::setDecoder(DecodeFn decode) {
  if (!decode) {
    worker_->setHandler({});
    return;
  }
  worker_->setHandler([this, decode = std::move(decode)](int index) {
    try {
      emit frameReady(index, toQImage(decode(index)));  // queued to the receiver's thread
    } catch (const std::exception& e) {
      emit frameFailed(index, QString::fromUtf8(e.what()));
    }
  });
}

void FrameLoader::request(int index) { worker_->request(index); }
void FrameLoader::waitIdle() { worker_->waitIdle(); }

QImage FrameLoader::toQImage(ImageRgb8 image) {
  if (image.empty()) return {};
  // The QImage owns the pixel buffer through a heap-held vector: no copy of the pixels.
  auto* buffer = new std::vector<std::uint8_t>(std::move(image.pixels));
  return QImage(buffer->data(), image.width, image.height, 3 * image.width, QImage::Format_RGB888,
                [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); }, buffer);
}

}  // namespace s4d::ui
