// dataset_params.json from memory, then written back (what the studio does on save).
#include <string_view>

#include "core/labels/dataset_params.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  s4d::fuzz::refusesOnlyWithFormatError([&] {
    const auto params = s4d::labels::parseDatasetParams(text, "dataset_params.json");
    // Writing refuses only what JSON cannot hold (documented: InvalidArgument).
    try {
      s4d::labels::datasetParamsToJson(params);
    } catch (const s4d::InvalidArgument&) {
    }
  });
  return 0;
}
