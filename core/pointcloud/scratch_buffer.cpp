#include "core/pointcloud/scratch_buffer.h"

namespace s4d {
namespace {

struct ThreadScratch {
  std::unique_ptr<std::uint8_t[]> bytes;
  std::size_t capacity = 0;
  bool borrowed = false;
};
thread_local ThreadScratch slots[2];

}  // namespace

ScratchBuffer::ScratchBuffer(std::size_t size, Slot slot) : slot_(slot) {
  ThreadScratch& tls = slots[slot];
  if (tls.borrowed) {  // nested use on one thread: fall back to a private allocation
    own_.reset(new std::uint8_t[size ? size : 1]);
    data_ = own_.get();
    return;
  }
  if (tls.capacity < size) {
    tls.bytes.reset();
    tls.bytes.reset(new std::uint8_t[size]);
    tls.capacity = size;
  }
  tls.borrowed = true;
  data_ = tls.bytes.get();
}

ScratchBuffer::~ScratchBuffer() {
  if (own_) return;
  ThreadScratch& tls = slots[slot_];
  tls.borrowed = false;
  if (tls.capacity > kKeepBytes) {
    tls.bytes.reset();
    tls.capacity = 0;
  }
}

}  // namespace s4d
