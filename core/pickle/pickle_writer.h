#pragma once
// Writes Values as Python pickles that pickle.load + numpy read back to identical values:
// same dtypes (byte order included), shapes, memory order, contents and dict key order.
//
// numpy arrays are written the way numpy pickles them for protocols 2-4
// (numpy.core.multiarray._reconstruct + BUILD state), so any numpy >= 1.x loads them
// (numpy 2 maps numpy.core to numpy._core when unpickling).

#include <filesystem>
#include <string>

#include "core/pickle/value.h"

namespace s4d::py {

struct PickleWriteOptions {
  // 2, 3 or 4. The default 4 (Python >= 3.4) groups opcodes in 64 KiB FRAMEs and writes
  // big array data outside frames; 3 is Python 3.0's; 2 also loads in Python 2.
  int protocol = 4;
  // Deeper nesting is refused (InvalidArgument); Python itself fails beyond about 1000.
  std::size_t maxDepth = 512;
};

// Throws InvalidArgument for a bad protocol, invalid UTF-8 in a str, arrays whose data
// do not match their shape, or nesting deeper than maxDepth.
std::string dumpPickle(const Value& value, const PickleWriteOptions& options = {});
// dumpPickle written atomically (writeFileAtomic).
void writePickle(const std::filesystem::path& path, const Value& value,
                 const PickleWriteOptions& options = {});

}  // namespace s4d::py
