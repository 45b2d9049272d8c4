// Reading and writing a label-like pickle of about 50 MB: pose arrays of 20k x 72 floats
// and a list of 20k point arrays, the shape of a long SLOPER4D sequence.

#include <benchmark/benchmark.h>

#include "core/pickle/pickle.h"

namespace {

using s4d::py::Array;
using s4d::py::Dict;
using s4d::py::Value;

const std::string& labelLikePickle() {
  static const std::string bytes = [] {
    constexpr int kFrames = 20000;
    std::vector<double> pose(kFrames * 72);
    for (std::size_t i = 0; i < pose.size(); ++i) pose[i] = 0.001 * static_cast<double>(i % 997);
    s4d::py::List clouds;
    std::vector<float> xyz(200 * 3);
    for (int f = 0; f < kFrames; ++f) {
      for (std::size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<float>(f + i);
      clouds.emplace_back(Array::fromValues<float>({200, 3}, xyz));
    }
    Dict second;
    second.set("pose", Value(Array::fromValues<double>({kFrames, 72}, pose)));
    second.set("opt_pose", Value(Array::fromValues<double>({kFrames, 72}, pose)));
    second.set("point_clouds", Value::list(std::move(clouds)));
    Dict root;
    root.set("second_person", Value(std::move(second)));
    return s4d::py::dumpPickle(Value(std::move(root)));
  }();
  return bytes;
}

void BM_ReadLabelLikePickle(benchmark::State& state) {
  const std::string& bytes = labelLikePickle();
  const std::span<const std::uint8_t> span(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                           bytes.size());
  for (auto _ : state) {
    Value v = s4d::py::loadPickle(span, "bench.pkl");
    benchmark::DoNotOptimize(v);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["MB"] = static_cast<double>(bytes.size()) / 1e6;
}
BENCHMARK(BM_ReadLabelLikePickle)->Unit(benchmark::kMillisecond);

void BM_WriteLabelLikePickle(benchmark::State& state) {
  const std::string& bytes = labelLikePickle();
  const Value v = s4d::py::loadPickle(
      {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "bench.pkl");
  for (auto _ : state) {
    std::string out = s4d::py::dumpPickle(v);
    benchmark::DoNotOptimize(out);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_WriteLabelLikePickle)->Unit(benchmark::kMillisecond);

}  // namespace
