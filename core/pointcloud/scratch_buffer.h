#pragma once
// Per-thread scratch bytes for readers that decode many frames in a row: reusing the same
// memory avoids a fresh allocation (and, on VMs, costly page faults) per frame. Buffers
// above kKeepBytes are released after use so a one-off huge map does not stay resident.

#include <cstddef>
#include <cstdint>
#include <memory>

namespace s4d {

class ScratchBuffer {
 public:
  static constexpr std::size_t kKeepBytes = std::size_t(64) << 20;

  // Independent buffers per thread, so a reader can hold the file while decoding it.
  enum Slot { kFileBytes = 0, kDecoded = 1 };

  // Borrows this thread's scratch memory with room for `size` bytes (contents undefined).
  explicit ScratchBuffer(std::size_t size, Slot slot = kDecoded);
  ~ScratchBuffer();
  ScratchBuffer(const ScratchBuffer&) = delete;
  ScratchBuffer& operator=(const ScratchBuffer&) = delete;

  std::uint8_t* data() { return data_; }

 private:
  std::uint8_t* data_ = nullptr;
  Slot slot_;
  std::unique_ptr<std::uint8_t[]> own_;  // when the thread's buffer is already borrowed
};

}  // namespace s4d
