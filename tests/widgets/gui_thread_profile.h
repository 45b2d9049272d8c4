#pragma once
// Test-only measurement of where the GUI thread spends its CPU time: an application whose
// notify() charges each event's thread CPU time (exclusive of nested events) to
// "<receiver class>:<event type>", and an event-loop stall meter (the longest gap between
// the runs of a 2 ms timer). Nothing here is asserted as a timing: tests print the figures.
#include <time.h>
#include <unistd.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEvent>
#include <QFile>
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

// CPU time (user + system, ms) of each of this process's threads now, summed by name: the
// GUI thread is "GUI"; Mesa names llvmpipe's rasterizer threads, other threads carry the
// process name. Threads that ended are not counted.
inline std::map<std::string, double> threadCpuByName() {
  std::map<std::string, double> byName;
  const long ticksPerMs = sysconf(_SC_CLK_TCK);
  const std::string self = std::to_string(getpid());
  QDir tasks("/proc/self/task");
  for (const QString& tid : tasks.entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    QFile statFile(tasks.filePath(tid) + "/stat");
    if (!statFile.open(QIODevice::ReadOnly)) continue;
    const QByteArray stat = statFile.readAll();
    const int open = stat.indexOf('('), close = stat.lastIndexOf(')');
    if (open < 0 || close < open) continue;
    // Fields after the name: state is field 3, utime 14 and stime 15.
    const QList<QByteArray> fields = stat.mid(close + 2).split(' ');
    if (fields.size() < 13) continue;
    const double ms = (fields[11].toDouble() + fields[12].toDouble()) * 1000.0 / ticksPerMs;
    const std::string name =
        tid.toStdString() == self ? "GUI" : stat.mid(open + 1, close - open - 1).toStdString();
    byName[name] += ms;
  }
  return byName;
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

  // Records every outermost event delivered on the GUI thread that takes `thresholdMs` of
  // wall time or more, and every gap of as long between two outermost events (time spent in
  // the event dispatcher itself: polling, reading X events, compositing outside an event).
  void startSlowLog(double thresholdMs) {
    slow_.clear();
    slowThresholdMs_ = thresholdMs;
    slowClock_.start();
    lastOuterEndMs_ = -1;
    logging_ = true;
  }
  void stopSlowLog() { logging_ = false; }
  struct SlowEvent {
    std::string key;  // "<receiver class>:<event type>", or "(between events)"
    double atMs = 0;  // since startSlowLog
    double wallMs = 0, cpuMs = 0;
  };
  const std::vector<SlowEvent>& slowEvents() const { return slow_; }

  bool notify(QObject* receiver, QEvent* event) override {
    if (logging_ && depth_ == 0 && QThread::currentThread() == thread())
      return notifyLogged(receiver, event);
    if (!profiling_ || QThread::currentThread() != thread())
      return QApplication::notify(receiver, event);
    return notifyProfiled(
        receiver, event,
        std::string(receiver->metaObject()->className()) + ":" + eventName(event->type()));
  }

  bool notifyProfiled(QObject* receiver, QEvent* event, const std::string& key) {
    ++depth_;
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
    --depth_;
    return result;
  }

 private:
  bool notifyLogged(QObject* receiver, QEvent* event) {
    const double t0 = slowClock_.nsecsElapsed() * 1e-6, c0 = threadCpuMs();
    if (lastOuterEndMs_ >= 0 && t0 - lastOuterEndMs_ >= slowThresholdMs_)
      slow_.push_back({"(between events)", lastOuterEndMs_, t0 - lastOuterEndMs_, -1});
    // The key is built before delivery: the receiver may be deleted by its event.
    std::string key =
        std::string(receiver->metaObject()->className()) + ":" + eventName(event->type());
    ++depth_;
    const bool result =
        profiling_ ? notifyProfiled(receiver, event, key) : QApplication::notify(receiver, event);
    --depth_;
    lastOuterEndMs_ = slowClock_.nsecsElapsed() * 1e-6;
    if (lastOuterEndMs_ - t0 >= slowThresholdMs_)
      slow_.push_back({std::move(key), t0, lastOuterEndMs_ - t0, threadCpuMs() - c0});
    return result;
  }

  static std::string eventName(QEvent::Type type) {
    const char* name = QMetaEnum::fromType<QEvent::Type>().valueToKey(type);
    return name ? name : std::to_string(static_cast<int>(type));
  }

  bool profiling_ = false, logging_ = false;
  int depth_ = 0;  // events being delivered on the GUI thread now
  double slowThresholdMs_ = 100, lastOuterEndMs_ = -1;
  QElapsedTimer slowClock_;
  std::vector<SlowEvent> slow_;
  std::map<std::string, std::pair<double, long>> charged_;  // ms, count
  std::vector<double> stack_;  // nested time of each event being delivered
};

// The longest time the event loop did not come round to a 2 ms timer (the GUI's freeze, to
// within 2 ms). Not a 0 ms timer: that keeps the GUI thread spinning through the event loop
// (about 100k turns a second), on a core the software rasterizer's threads, which each
// window composite waits for, then cannot use; the studio itself never spins.
class StallMeter {
 public:
  StallMeter() {
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.setInterval(2);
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
