#pragma once
// A worker thread that serves only the newest request: while one request runs, later ones
// replace each other, so scrubbing through frames never builds a queue. The handler runs
// on the worker thread; it hands results to the GUI thread itself (queued signal/invoke).

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace s4d::ui {

class LatestRequestWorker {
 public:
  using Handler = std::function<void(int request)>;

  LatestRequestWorker();
  ~LatestRequestWorker();
  LatestRequestWorker(const LatestRequestWorker&) = delete;
  LatestRequestWorker& operator=(const LatestRequestWorker&) = delete;

  // Replaces the handler; waits until a request in progress has finished.
  void setHandler(Handler handler);
  void request(int value);
  // Blocks until no request is pending or running (for tests and shutdown).
  void waitIdle();

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable wake_;
  Handler handler_;
  int pending_ = -1;
  bool hasPending_ = false;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace s4d::ui
