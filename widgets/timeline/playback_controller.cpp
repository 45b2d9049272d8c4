#include "widgets/timeline/playback_controller.h"

#include <algorithm>
#include <cmath>

namespace s4d::ui {

PlaybackController::PlaybackController(QObject* parent) : QObject(parent) {
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(10);
  connect(&timer_, &QTimer::timeout, this, &PlaybackController::tick);
}

void PlaybackController::setFrameTimes(std::vector<double> times) {
  pause();
  times_ = std::move(times);
  current_ = 0;
  loopFirst_ = 0;
  loopLast_ = -1;
  emit currentFrameChanged(current_, currentTime());
}

double PlaybackController::currentTime() const {
  return times_.empty() ? 0.0 : times_[static_cast<std::size_t>(current_)];
}

int PlaybackController::frameNearest(double time) const {
  if (times_.empty()) return 0;
  const auto it = std::lower_bound(times_.begin(), times_.end(), time);
  if (it == times_.begin()) return 0;
  if (it == times_.end()) return frameCount() - 1;
  const int hi = static_cast<int>(it - times_.begin());
  return (time - times_[hi - 1] <= *it - time) ? hi - 1 : hi;
}

void PlaybackController::setLoopRange(int first, int last) {
  loopFirst_ = first;
  loopLast_ = last;
}

void PlaybackController::setCurrentFrame(int frame) {
  if (times_.empty()) return;
  frame = std::clamp(frame, 0, frameCount() - 1);
  if (frame == current_) return;
  current_ = frame;
  emit currentFrameChanged(current_, currentTime());
}

void PlaybackController::step(int delta) {
  pause();
  setCurrentFrame(current_ + delta);
}

void PlaybackController::seekTime(double time) { setCurrentFrame(frameNearest(time)); }

void PlaybackController::play() {
  if (times_.size() < 2 || isPlaying()) return;
  if (current_ >= frameCount() - 1) setCurrentFrame(hasLoop() ? loopFirst_ : 0);
  playStartMaster_ = currentTime();
  clock_.start();
  timer_.start();
  emit playingChanged(true);
}

void PlaybackController::pause() {
  if (!isPlaying()) return;
  timer_.stop();
  emit playingChanged(false);
}

void PlaybackController::togglePlay() { isPlaying() ? pause() : play(); }

void PlaybackController::setSpeed(double speed) {
  speed = std::clamp(speed, 0.25, 4.0);
  if (speed == speed_) return;
  if (isPlaying()) {  // restart the wall clock so the speed change does not jump
    playStartMaster_ = currentTime();
    clock_.start();
  }
  speed_ = speed;
  emit speedChanged(speed_);
}

void PlaybackController::tick() {
  // Follow wall time, so playback keeps its rate even when a frame takes long to show.
  const double target = playStartMaster_ + clock_.nsecsElapsed() * 1e-9 * speed_;
  const int last = hasLoop() ? std::min(loopLast_, frameCount() - 1) : frameCount() - 1;
  int frame = frameNearest(target);
  if (times_[static_cast<std::size_t>(frame)] > target && frame > 0) --frame;
  if (frame >= last && target >= times_[static_cast<std::size_t>(last)]) {
    if (hasLoop()) {
      setCurrentFrame(loopFirst_);
      playStartMaster_ = currentTime();
      clock_.start();
      return;
    }
    setCurrentFrame(last);
    pause();
    return;
  }
  setCurrentFrame(frame);
}

}  // namespace s4d::ui
