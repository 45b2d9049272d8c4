#pragma once
// Upper bounds that protect against hostile or corrupt headers: a file that claims more
// than these is refused before anything is allocated.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/error.h"

namespace s4d::limits {

inline constexpr std::uint64_t kMaxPointsPerCloud = 500'000'000;   // a 500M-point scene map
inline constexpr std::uint64_t kMaxArrayBytes = 8ull << 30;        // one array: 8 GiB
inline constexpr std::uint64_t kMaxTextLineBytes = 64ull << 20;    // one text line: 64 MiB

// Throws FormatError(file, ...) unless count * elementSize <= kMaxArrayBytes and, when the
// file size is known (available > 0), the data can fit in what is left of the file.
inline void checkAllocation(const std::string& file, std::uint64_t count,
                            std::uint64_t elementSize, const char* what,
                            std::uint64_t available = 0) {
  if (elementSize != 0 && count > kMaxArrayBytes / elementSize)
    throw FormatError(file, std::string(what) + " asks for " + std::to_string(count) +
                                " elements, more than the limit of " +
                                std::to_string(kMaxArrayBytes / elementSize));
  if (available > 0 && count * elementSize > available)
    throw FormatError(file, std::string(what) + " needs " + std::to_string(count * elementSize) +
                                " bytes but only " + std::to_string(available) +
                                " remain in the file (truncated?)");
}

}  // namespace s4d::limits
