#include "widgets/common/latest_request_worker.h"

#include "widgets/common/background_priority.h"

namespace s4d::ui {

LatestRequestWorker::LatestRequestWorker() : thread_([this] { run(); }) {}

LatestRequestWorker::~LatestRequestWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void LatestRequestWorker::setHandler(Handler handler) {
  std::unique_lock lock(mutex_);
  wake_.wait(lock, [this] { return !busy_; });
  handler_ = std::move(handler);
  hasPending_ = false;
}

void LatestRequestWorker::request(int value) {
  {
    std::lock_guard lock(mutex_);
    pending_ = value;
    hasPending_ = true;
  }
  wake_.notify_all();
}

void LatestRequestWorker::waitIdle() {
  std::unique_lock lock(mutex_);
  wake_.wait(lock, [this] { return !busy_ && (!hasPending_ || !handler_); });
}

void LatestRequestWorker::run() {
  lowerThisThreadToBackground();  // loading the next frame must not stall the GUI drawing it
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || (hasPending_ && handler_); });
    if (stop_) return;
    const int value = pending_;
    hasPending_ = false;
    busy_ = true;
    Handler handler = handler_;
    lock.unlock();
    handler(value);  // handlers catch their own errors
    lock.lock();
    busy_ = false;
    wake_.notify_all();
  }
}

}  // namespace s4d::ui
