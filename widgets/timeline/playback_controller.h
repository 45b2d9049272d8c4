#pragma once
// The master clock of the studio: the current LiDAR frame, play/pause at a speed, stepping,
// seeking by time and an optional loop range. Every pane follows currentFrameChanged.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <vector>

namespace s4d::ui {

class PlaybackController : public QObject {
  Q_OBJECT
 public:
  explicit PlaybackController(QObject* parent = nullptr);

  // Master times (seconds, LiDAR clock) of the frames, sorted. Resets to frame 0.
  void setFrameTimes(std::vector<double> times);
  const std::vector<double>& frameTimes() const { return times_; }
  int frameCount() const { return static_cast<int>(times_.size()); }
  int currentFrame() const { return current_; }
  double currentTime() const;
  bool isPlaying() const { return timer_.isActive(); }
  double speed() const { return speed_; }
  int frameNearest(double time) const;

  void setLoopRange(int first, int last);  // inclusive; first > last clears it
  bool hasLoop() const { return loopFirst_ <= loopLast_; }
  int loopFirst() const { return loopFirst_; }  // meaningful when hasLoop()
  int loopLast() const { return loopLast_; }

 public slots:
  void setCurrentFrame(int frame);
  void step(int delta);
  void seekTime(double time);
  void goToStart() { setCurrentFrame(0); }
  void goToEnd() { setCurrentFrame(frameCount() - 1); }
  void play();
  void pause();
  void togglePlay();
  void setSpeed(double speed);  // clamped to [0.25, 4]

 signals:
  void currentFrameChanged(int frame, double time);
  void playingChanged(bool playing);
  void speedChanged(double speed);

 private:
  void tick();

  std::vector<double> times_;
  int current_ = 0;
  double speed_ = 1.0;
  int loopFirst_ = 0, loopLast_ = -1;
  QTimer timer_;
  QElapsedTimer clock_;
  double playStartMaster_ = 0;
};

}  // namespace s4d::ui
