#pragma once
// Test-only measurement of where the GUI thread spends its CPU time: an application whose
// notify() charges each event's thread CPU time (exclusive of nested events) to
// "<receiver class>:<event type>", and an event-loop stall meter (the longest gap between
// the runs of a 0 ms timer). Nothing here is asserted as a timing: tests print the figures.
#include <time.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QEvent>
#include <QMetaEnum>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace s4d::test {

inline double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

inline double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

class ProfilingApplication : public QApplication {
 public:
  using QApplication::QApplication;

  // Starts charging events (clears what was charged before unless told to keep it).
  void startProfile(bool clear = true) {
    if (clear) charged_.clear();
    stack_.clear();
    profiling_ = true;
  }
  void stopProfile() { profiling_ = false; }
  struct Charge {
    std::string key;  // "<receiver class>:<event type>"
    double ms = 0;    // GUI-thread CPU, nested events excluded
    long count = 0;   // events delivered
  };
  // Largest first.
  std::vector<Charge> profile() const {
    std::vector<Charge> v;
    for (const auto& [key, c] : charged_) v.push_back({key, c.first, c.second});
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.ms > b.ms; });
    return v;
  }

  bool notify(QObject* receiver, QEvent* event) override {
    if (!profiling_ || QThread::currentThread() != thread())
      return QApplication::notify(receiver, event);
    const std::string key =
        std::string(receiver->metaObject()->className()) + ":" + eventName(event->type());
    stack_.push_back(0.0);
    const double t0 = threadCpuMs();
    const bool result = QApplication::notify(receiver, event);
    const double total = threadCpuMs() - t0;
    const double nested = stack_.back();
    stack_.pop_back();
    auto& charge = charged_[key];
    charge.first += total - nested;
    ++charge.second;
    if (!stack_.empty()) stack_.back() += total;
    return result;
  }

 private:
  static std::string eventName(QEvent::Type type) {
    const char* name = QMetaEnum::fromType<QEvent::Type>().valueToKey(type);
    return name ? name : std::to_string(static_cast<int>(type));
  }

  bool profiling_ = false;
  std::map<std::string, std::pair<double, long>> charged_;  // ms, count
  std::vector<double> stack_;  // nested time of each event being delivered
};

// The longest time the event loop did not come round to a 0 ms timer (the GUI's freeze).
class StallMeter {
 public:
  StallMeter() {
    timer_.setInterval(0);
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      const double now = clock_.nsecsElapsed() * 1e-6;
      longest_ = std::max(longest_, now - last_);
      last_ = now;
      ++ticks_;
    });
  }
  void start() {
    longest_ = 0;
    ticks_ = 0;
    clock_.start();
    last_ = 0;
    timer_.start();
  }
  void stop() { timer_.stop(); }
  double longestMs() const { return longest_; }
  long ticks() const { return ticks_; }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  double last_ = 0, longest_ = 0;
  long ticks_ = 0;
};

}  // namespace s4d::test
