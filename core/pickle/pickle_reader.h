#pragma once
// Reads the subset of Python pickle (protocols 0-5 opcodes as Python 3 emits them for
// protocols 2-5) that SLOPER4D label files use: basic Python types and numpy arrays.
//
// Safe on hostile input: only whitelisted globals (numpy array/dtype/scalar reconstruction,
// _codecs.encode, collections.OrderedDict, bytes/bytearray) are accepted, lengths are
// checked against the file before anything is allocated, and every problem is a
// FormatError naming the file and the byte offset of the opcode.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "core/pickle/value.h"

namespace s4d::py {

struct PickleReadOptions {
  // Objects (containers, strings, bytes, arrays) one file may create: bounds the memory a
  // hostile file can make us allocate. A 50 MB label file creates about 100k.
  std::size_t maxObjects = std::size_t{1} << 24;
  // Deepest nesting of containers accepted (Python's own recursion limit is about 1000).
  std::size_t maxDepth = 512;
};

// `fileName` is used in error messages only.
Value loadPickle(std::span<const std::uint8_t> bytes, const std::string& fileName,
                 const PickleReadOptions& options = {});
Value readPickle(const std::filesystem::path& path, const PickleReadOptions& options = {});

}  // namespace s4d::py
