// The job runner: work runs off the GUI thread, progress and completion arrive on the GUI
// thread, cancel stops a job at its next check, errors are reported, jobs queue in order.
#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <atomic>

#include "app/jobs/job_runner.h"
#include "core/base/error.h"

using s4d::JobContext;
using s4d::app::JobRunner;

class JobRunnerTest : public QObject {
  Q_OBJECT
 private slots:
  void runsOffTheGuiThreadAndReportsOnIt() {
    JobRunner runner(nullptr, 1);
    QThread* gui = QThread::currentThread();
    std::atomic<QThread*> workerThread{nullptr};
    QThread* doneThread = nullptr;
    bool done = false;
    QSignalSpy progress(&runner, &JobRunner::jobProgress);
    runner.submit("work", [&](JobContext& job) {
      workerThread = QThread::currentThread();
      job.reportProgress(1.0, "finished");
    }, [&] { done = true; doneThread = QThread::currentThread(); });
    QTRY_VERIFY(done);
    QVERIFY(workerThread.load() != gui);
    QCOMPARE(doneThread, gui);
    QVERIFY(progress.count() >= 1);
    QCOMPARE(progress.last().at(1).toDouble(), 1.0);
    QCOMPARE(runner.activeCount(), 0);
  }

  void cancelStopsAtTheNextCheck() {
    JobRunner runner(nullptr, 1);
    std::atomic<bool> started{false};
    bool cancelled = false, done = false;
    const int id = runner.submit("loop", [&](JobContext& job) {
      started = true;
      for (;;) {
        job.throwIfCancelled();
        QThread::msleep(1);
      }
    }, [&] { done = true; }, [&](const QString&, bool c) { cancelled = c; });
    QTRY_VERIFY(started.load());
    runner.cancel(id);
    QTRY_VERIFY(cancelled);
    QVERIFY(!done);
  }

  void errorsAreReportedWithTheirMessage() {
    JobRunner runner(nullptr, 1);
    QString message;
    bool wasCancelled = true;
    runner.submit("bad", [](JobContext&) { throw s4d::FormatError("/data/x.pcd", "truncated"); }, {},
                  [&](const QString& m, bool c) { message = m; wasCancelled = c; });
    QTRY_VERIFY(!message.isEmpty());
    QCOMPARE(message, QString("/data/x.pcd: truncated"));
    QVERIFY(!wasCancelled);
  }

  void jobsRunInSubmissionOrder() {
    JobRunner runner(nullptr, 1);
    std::vector<int> order;
    std::mutex m;
    for (int i = 0; i < 5; ++i)
      runner.submit(QString::number(i), [&, i](JobContext&) {
        std::lock_guard lock(m);
        order.push_back(i);
      });
    QCOMPARE(runner.activeCount(), 5);
    QTRY_COMPARE(runner.activeCount(), 0);
    QCOMPARE(order, (std::vector<int>{0, 1, 2, 3, 4}));
  }
};

QTEST_MAIN(JobRunnerTest)
#include "test_job_runner.moc"
