#pragma once
// One generated capture per test executable and set of options, shared by every test process
// ctest starts. ctest runs each TEST in a process of its own, so a fixture's static
// SetUpTestSuite generates once per test, not once per executable; under the sanitizers that
// was most of the suite's time. The first process generates the capture under a file lock into
// <build>/test-cache/; every caller gets its own copy, so a test may change, truncate or delete
// its files freely. The cache is keyed by every option and by the executable's identity (a
// relinked executable, with a changed generator, makes a new one).

#include <filesystem>

#include "core/synth/generator.h"
#include "core/synth/synth_options.h"

namespace s4d::test {

// Behaves as synth::generateCapture(options, outDir, job) with a job that never cancels: the
// same files in outDir (byte-identical: the generator is deterministic) and the same summary.
synth::SynthSummary generateCaptureCached(const synth::SynthOptions& options,
                                          const std::filesystem::path& outDir);

}  // namespace s4d::test
