#pragma once
// Streaming access to .npy data: the parser pulls bytes from a ByteSource, so an array is
// read straight into its final buffer from a file or from a (compressed) zip entry.

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/npz/npy.h"

namespace s4d {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Reads up to n bytes into dst; returns how many were read (fewer only at the end).
  virtual std::size_t read(std::uint8_t* dst, std::size_t n) = 0;
  static constexpr std::uint64_t kUnknown = ~std::uint64_t{0};
  // Bytes left in the stream, or kUnknown (used to refuse lying headers before allocating).
  virtual std::uint64_t remaining() const = 0;
};

// Parses one .npy stream. `file` and `name` (the array name, may be empty) go into every
// error. The header's shape is checked against limits and remaining() before allocating.
NpyArray readNpyFrom(ByteSource& source, const std::string& file, const std::string& name);

// A ByteSource over [offset, offset + length) of an open FILE*.
class FileRangeSource final : public ByteSource {
 public:
  FileRangeSource(std::FILE* file, std::uint64_t length) : file_(file), left_(length) {}
  std::size_t read(std::uint8_t* dst, std::size_t n) override;
  std::uint64_t remaining() const override { return left_; }

 private:
  std::FILE* file_;
  std::uint64_t left_;
};

}  // namespace s4d
