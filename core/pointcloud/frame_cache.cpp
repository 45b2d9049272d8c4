#include "core/pointcloud/frame_cache.h"

namespace s4d {

FrameCache::FrameCache(std::size_t budgetBytes, Loader loader)
    : loader_(std::move(loader)), budget_(budgetBytes) {}

FrameCache::Frame FrameCache::get(std::size_t index) {
  std::unique_lock lock(mutex_);
  auto it = entries_.find(index);
  if (it != entries_.end()) {
    ++stats_.hits;
    Entry& e = it->second;
    if (e.ready) lru_.splice(lru_.begin(), lru_, e.lru);
    std::shared_future<Frame> f = e.frame;
    lock.unlock();
    return f.get();  // waits when another thread is still loading it
  }
  ++stats_.misses;
  std::promise<Frame> promise;
  entries_[index].frame = promise.get_future().share();
  lock.unlock();

  Frame frame;
  try {
    frame = loader_(index);
    if (!frame) frame = std::make_shared<const PointCloud>();
  } catch (...) {
    promise.set_exception(std::current_exception());
    lock.lock();
    entries_.erase(index);
    throw;
  }
  promise.set_value(frame);
  lock.lock();
  it = entries_.find(index);
  if (it != entries_.end() && !it->second.ready) {  // clear() may have dropped it meanwhile
    Entry& e = it->second;
    e.ready = true;
    e.bytes = frame->memoryBytes();
    lru_.push_front(index);
    e.lru = lru_.begin();
    stats_.bytes += e.bytes;
    evictLocked(index);
  }
  return frame;
}

void FrameCache::evictLocked(std::size_t keep) {
  while (stats_.bytes > budget_ && !lru_.empty()) {
    const std::size_t victim = lru_.back();
    if (victim == keep) break;  // only the newest is left
    lru_.pop_back();
    auto it = entries_.find(victim);
    stats_.bytes -= it->second.bytes;
    entries_.erase(it);
    ++stats_.evictions;
  }
}

bool FrameCache::contains(std::size_t index) const {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(index);
  return it != entries_.end() && it->second.ready;
}

void FrameCache::setBudget(std::size_t budgetBytes) {
  std::lock_guard lock(mutex_);
  budget_ = budgetBytes;
  evictLocked(lru_.empty() ? std::size_t(-1) : lru_.front());
}

std::size_t FrameCache::budget() const {
  std::lock_guard lock(mutex_);
  return budget_;
}

void FrameCache::clear() {
  std::lock_guard lock(mutex_);
  // Loads in flight stay registered until they finish; only ready frames go.
  for (std::size_t index : lru_) entries_.erase(index);
  lru_.clear();
  stats_.bytes = 0;
}

FrameCache::Stats FrameCache::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.entries = lru_.size();
  return s;
}

}  // namespace s4d
