#include "core/video/decoded_frame_cache.h"

namespace s4d {

DecodedFrameCache::DecodedFrameCache(std::size_t budgetBytes) : budget_(budgetBytes) {}

std::shared_ptr<const ImageRgb8> DecodedFrameCache::get(const FrameKey& key) {
  std::lock_guard lock(mutex_);
  const auto it = map_.find(key);
  if (it == map_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->frame;
}

bool DecodedFrameCache::contains(const FrameKey& key) const {
  std::lock_guard lock(mutex_);
  return map_.count(key) != 0;
}

void DecodedFrameCache::put(const FrameKey& key, std::shared_ptr<const ImageRgb8> frame) {
  if (!frame) return;
  const std::size_t bytes = frame->pixels.size();
  std::lock_guard lock(mutex_);
  if (const auto it = map_.find(key); it != map_.end()) {
    used_ -= it->second->bytes;
    lru_.erase(it->second);
    map_.erase(it);
  }
  if (bytes > budget_) return;
  lru_.push_front(Entry{key, std::move(frame), bytes});
  map_[key] = lru_.begin();
  used_ += bytes;
  evictLocked();
}

void DecodedFrameCache::evictLocked() {
  while (used_ > budget_ && !lru_.empty()) {
    used_ -= lru_.back().bytes;
    map_.erase(lru_.back().key);
    lru_.pop_back();
  }
}

void DecodedFrameCache::clear() {
  std::lock_guard lock(mutex_);
  lru_.clear();
  map_.clear();
  used_ = 0;
}

void DecodedFrameCache::setBudget(std::size_t budgetBytes) {
  std::lock_guard lock(mutex_);
  budget_ = budgetBytes;
  evictLocked();
}

std::size_t DecodedFrameCache::budgetBytes() const {
  std::lock_guard lock(mutex_);
  return budget_;
}
std::size_t DecodedFrameCache::bytesUsed() const {
  std::lock_guard lock(mutex_);
  return used_;
}
std::size_t DecodedFrameCache::size() const {
  std::lock_guard lock(mutex_);
  return map_.size();
}

}  // namespace s4d
