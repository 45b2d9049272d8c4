// Python pickle (protocols 0-5, numpy arrays) from memory, then read as SLOPER4D labels.
#include <span>

#include "core/labels/labels.h"
#include "core/pickle/pickle_reader.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  s4d::fuzz::refusesOnlyWithFormatError([&] {
    const s4d::py::Value value = s4d::py::loadPickle(std::span(data, size), "fuzz.pkl");
    s4d::labels::labelsFromValue(value, "fuzz.pkl");
  });
  return 0;
}
