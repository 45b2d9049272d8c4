#include "app/jobs/job_runner.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <QPointer>
#include <atomic>
#include <mutex>

#include "core/base/error.h"
#include "core/base/log.h"
#include "widgets/common/background_priority.h"

namespace s4d::app {

struct JobRunner::Job : JobContext {
  int id = 0;
  QString title;
  Done onDone;
  Failed onFailed;
  std::atomic<bool> cancelled{false};
  QPointer<JobRunner> runner;
  std::mutex progressMutex;
  QElapsedTimer sinceReport;
  double lastFraction = -1;

  void reportProgress(double fraction, std::string_view stage) override {
    {
      // Throttle: at most every 50 ms unless finished, so workers cannot flood the GUI.
      std::lock_guard lock(progressMutex);
      if (sinceReport.isValid() && sinceReport.elapsed() < 50 && fraction < 1.0) return;
      sinceReport.restart();
      lastFraction = fraction;
    }
    const QString s = QString::fromUtf8(stage.data(), static_cast<int>(stage.size()));
    if (JobRunner* r = runner.data())
      QMetaObject::invokeMethod(r, [r, id = id, fraction, s] { emit r->jobProgress(id, fraction, s); },
                                Qt::QueuedConnection);
  }
  bool isCancelled() const override { return cancelled.load(std::memory_order_relaxed); }
};

JobRunner::JobRunner(QObject* parent, int threads) : QObject(parent) {
  pool_.setMaxThreadCount(threads);
}

JobRunner::~JobRunner() {
  cancelAll();
  pool_.waitForDone();
}

int JobRunner::submit(const QString& title, Work work, Done onDone, Failed onFailed) {
  auto job = std::make_shared<Job>();
  job->id = nextId_++;
  job->title = title;
  job->onDone = std::move(onDone);
  job->onFailed = std::move(onFailed);
  job->runner = this;
  jobs_[job->id] = job;
  emit jobQueued(job->id, title);
  pool_.start([this, job, work = std::move(work)] {
    // Jobs, and the threads they start (the video decoder opened with a sequence), yield
    // to the GUI thread.
    ui::lowerThisThreadToBackground();
    bool ok = false, cancelled = false;
    QString message;
    try {
      job->throwIfCancelled();
      work(*job);
      ok = true;
    } catch (const Cancelled&) {
      cancelled = true;
      message = tr("cancelled");
    } catch (const std::exception& e) {
      message = QString::fromUtf8(e.what());
    } catch (...) {
      message = tr("unknown error");
    }
    QMetaObject::invokeMethod(this, [this, id = job->id, ok, cancelled, message] { finish(id, ok, cancelled, message); },
                              Qt::QueuedConnection);
  });
  return job->id;
}

void JobRunner::finish(int id, bool ok, bool cancelled, const QString& message) {
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return;
  const std::shared_ptr<Job> job = it->second;
  jobs_.erase(it);
  if (ok) {
    log::info("job done: ", job->title.toStdString());
    if (job->onDone) job->onDone();
  } else {
    if (!cancelled) log::error(job->title.toStdString(), ": ", message.toStdString());
    if (job->onFailed) job->onFailed(message, cancelled);
  }
  emit jobFinished(id, job->title, ok, message);
}

void JobRunner::cancel(int id) {
  if (auto it = jobs_.find(id); it != jobs_.end()) it->second->cancelled = true;
}

void JobRunner::cancelAll() {
  for (auto& [id, job] : jobs_) job->cancelled = true;
}

void JobRunner::waitForDone() { pool_.waitForDone(); }

}  // namespace s4d::app
