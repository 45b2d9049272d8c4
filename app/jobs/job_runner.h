#pragma once
// Runs long work off the GUI thread (COLMAP-style): the work is a plain function over a
// JobContext; progress and completion come back to the GUI thread through queued calls,
// and the completion callbacks run there. Jobs run in submission order on a small pool.

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <functional>
#include <map>
#include <memory>

#include "core/base/job.h"

namespace s4d::app {

class JobRunner : public QObject {
  Q_OBJECT
 public:
  using Work = std::function<void(JobContext&)>;
  using Done = std::function<void()>;
  using Failed = std::function<void(const QString& message, bool cancelled)>;

  explicit JobRunner(QObject* parent = nullptr, int threads = 1);
  ~JobRunner() override;  // cancels everything and waits

  int submit(const QString& title, Work work, Done onDone = {}, Failed onFailed = {});
  void cancel(int id);
  void cancelAll();
  int activeCount() const { return static_cast<int>(jobs_.size()); }
  // Blocks the caller until all jobs finished (tests and headless use only, never the GUI).
  void waitForDone();

 signals:
  void jobQueued(int id, const QString& title);
  void jobProgress(int id, double fraction, const QString& stage);
  void jobFinished(int id, const QString& title, bool ok, const QString& message);

 private:
  struct Job;
  void finish(int id, bool ok, bool cancelled, const QString& message);

  QThreadPool pool_;
  std::map<int, std::shared_ptr<Job>> jobs_;
  int nextId_ = 1;
};

}  // namespace s4d::app
