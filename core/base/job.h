#pragma once
// The context a long-running algorithm receives: it reports progress and asks whether it
// should stop. Algorithms stay synchronous and know nothing of threads; the app runs them
// on a worker and implements this interface (see app/jobs).

#include <atomic>
#include <string_view>

#include "core/base/error.h"

namespace s4d {

class JobContext {
 public:
  virtual ~JobContext() = default;
  // fraction in [0, 1]; stage is a short human-readable label ("decoding frames").
  virtual void reportProgress(double fraction, std::string_view stage) = 0;
  virtual bool isCancelled() const = 0;

  void throwIfCancelled() const {
    if (isCancelled()) throw Cancelled();
  }
};

// For callers that want neither progress nor cancellation (tests, one-shot tools).
class NullJobContext final : public JobContext {
 public:
  void reportProgress(double, std::string_view) override {}
  bool isCancelled() const override { return false; }
};

// A context whose cancel flag can be set from any thread; progress is ignored.
class CancellableJobContext : public JobContext {
 public:
  void reportProgress(double, std::string_view) override {}
  bool isCancelled() const override { return cancelled_.load(std::memory_order_relaxed); }
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

// Maps progress of a sub-task onto [begin, end] of a parent's range.
class SubJobContext final : public JobContext {
 public:
  SubJobContext(JobContext& parent, double begin, double end)
      : parent_(parent), begin_(begin), end_(end) {}
  void reportProgress(double fraction, std::string_view stage) override {
    parent_.reportProgress(begin_ + (end_ - begin_) * fraction, stage);
  }
  bool isCancelled() const override { return parent_.isCancelled(); }

 private:
  JobContext& parent_;
  double begin_, end_;
};

}  // namespace s4d
