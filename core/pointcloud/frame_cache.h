#pragma once
// A bounded, thread-safe LRU cache of loaded point-cloud frames. The budget is in bytes
// (PointCloud::memoryBytes). A frame asked for by several threads at once is loaded once;
// the others wait for it. Callers keep frames alive through the shared_ptr after eviction.

#include <cstddef>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "core/model/point_cloud.h"

namespace s4d {

class FrameCache {
 public:
  using Frame = std::shared_ptr<const PointCloud>;
  using Loader = std::function<Frame(std::size_t index)>;

  struct Stats {
    std::size_t hits = 0, misses = 0, evictions = 0;
    std::size_t bytes = 0, entries = 0;
  };

  // `loader` may throw; the error reaches every caller waiting for that frame and nothing
  // is cached. The most recently loaded frame is kept even when it alone exceeds the budget.
  FrameCache(std::size_t budgetBytes, Loader loader);

  Frame get(std::size_t index);
  bool contains(std::size_t index) const;
  void setBudget(std::size_t budgetBytes);
  std::size_t budget() const;
  void clear();
  Stats stats() const;

 private:
  struct Entry {
    std::shared_future<Frame> frame;
    std::size_t bytes = 0;
    bool ready = false;
    std::list<std::size_t>::iterator lru;  // valid when ready
  };
  void evictLocked(std::size_t keep);

  Loader loader_;
  mutable std::mutex mutex_;
  std::size_t budget_;
  std::unordered_map<std::size_t, Entry> entries_;
  std::list<std::size_t> lru_;  // front = most recently used, ready entries only
  Stats stats_;
};

}  // namespace s4d
