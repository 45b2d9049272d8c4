#pragma once
// A bounded, thread-safe cache of decoded frames, least recently used out first. The budget is
// in bytes of pixels; the player keeps the frames around the playhead (the ones it and the
// prefetcher touched last) and stays within the budget whatever the video's resolution.

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "core/model/image.h"

namespace s4d {

// A frame at a given output size (0 x 0 = the video's own size).
struct FrameKey {
  int index = 0;
  int width = 0, height = 0;
  bool operator==(const FrameKey&) const = default;
};

class DecodedFrameCache {
 public:
  explicit DecodedFrameCache(std::size_t budgetBytes);

  static std::size_t megabytes(std::size_t mb) { return mb << 20; }

  // The frame, marked as most recently used; nullptr when not cached.
  std::shared_ptr<const ImageRgb8> get(const FrameKey& key);
  bool contains(const FrameKey& key) const;
  // Stores (or replaces) a frame and evicts the least recently used ones beyond the budget.
  // A frame larger than the whole budget is not stored.
  void put(const FrameKey& key, std::shared_ptr<const ImageRgb8> frame);
  void clear();
  void setBudget(std::size_t budgetBytes);

  std::size_t budgetBytes() const;
  std::size_t bytesUsed() const;
  std::size_t size() const;

 private:
  struct KeyHash {
    std::size_t operator()(const FrameKey& k) const {
      return std::hash<long long>()((static_cast<long long>(k.index) << 32) ^
                                    (static_cast<long long>(k.width) << 16) ^ k.height);
    }
  };
  struct Entry {
    FrameKey key;
    std::shared_ptr<const ImageRgb8> frame;
    std::size_t bytes;
  };
  void evictLocked();

  mutable std::mutex mutex_;
  std::size_t budget_;
  std::size_t used_ = 0;
  std::list<Entry> lru_;  // front = most recent
  std::unordered_map<FrameKey, std::list<Entry>::iterator, KeyHash> map_;
};

}  // namespace s4d
