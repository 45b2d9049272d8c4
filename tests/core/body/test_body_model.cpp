// BodyModel loading: round trips and clear errors for broken model files.
#include <gtest/gtest.h>

#include "body_test_util.h"
#include "core/base/error.h"
#include "core/npz/npz.h"
#include "test_support.h"

using namespace s4d;

namespace {

// Loads `path` and expects a FormatError naming it whose message contains `word`.
void expectLoadError(const std::filesystem::path& path, const std::string& word) {
  try {
    BodyModel::load(path);
    ADD_FAILURE() << "expected FormatError for " << path;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

// A tiny valid model's arrays (V = 4), to break one at a time.
std::map<std::string, NpyArray> tinyModel() {
  std::map<std::string, NpyArray> a;
  const int V = 4;
  std::vector<double> vt = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  a["v_template"] = NpyArray::fromValues<double>({V, 3}, vt);
  std::vector<std::int32_t> f = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  a["f"] = NpyArray::fromValues<std::int32_t>({4, 3}, f);
  std::vector<double> jr(24 * V, 0.25);
  a["J_regressor"] = NpyArray::fromValues<double>({24, V}, jr);
  std::vector<double> w(V * 24, 0.0);
  for (int v = 0; v < V; ++v) w[v * 24] = 1.0;
  a["weights"] = NpyArray::fromValues<double>({V, 24}, w);
  a["shapedirs"] = NpyArray(NpyDType::of<double>(), {V, 3, 10});
  a["posedirs"] = NpyArray(NpyDType::of<float>(), {V, 3, 207});
  std::vector<std::int64_t> kt(48);
  const int parents[24] = {-1, 0, 0, 0,  1,  2,  3,  4,  5,  6,  7,  8,
                           9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  for (int j = 0; j < 24; ++j) kt[j] = parents[j], kt[24 + j] = j;
  a["kintree_table"] = NpyArray::fromValues<std::int64_t>({2, 24}, kt);
  return a;
}

}  // namespace

TEST(BodyModel, SavedModelLoadsBackIdentically) {
  test::TempDir dir("body");
  const BodyModel& m = test::proceduralModel();
  m.save(dir / "model.npz");
  const BodyModel back = BodyModel::load(dir / "model.npz");
  EXPECT_EQ(back.vTemplate(), m.vTemplate());
  EXPECT_EQ(back.faces(), m.faces());
  EXPECT_EQ(back.jointRegressor(), m.jointRegressor());
  EXPECT_EQ(back.weights(), m.weights());
  EXPECT_EQ(back.shapedirs(), m.shapedirs());
  EXPECT_EQ(back.posedirs(), m.posedirs());
  EXPECT_EQ(back.parents(), m.parents());
  // numpy sees the documented layout.
  const auto r = test::runPython(R"(
import numpy as np
m = np.load(')" + (dir / "model.npz").string() +
                                 R"(')
V = m['v_template'].shape[0]
assert m['v_template'].dtype == np.float64 and m['f'].shape[1] == 3
assert m['J_regressor'].shape == (24, V) and m['weights'].shape == (V, 24)
assert m['shapedirs'].shape == (V, 3, 10) and m['posedirs'].shape == (V, 3, 207)
assert m['kintree_table'].shape == (2, 24) and list(m['kintree_table'][0][:4]) == [-1, 0, 0, 0]
assert np.allclose(m['weights'].sum(1), 1)
print('OK')
)");
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST(BodyModel, BrokenModelFilesGiveErrorsNamingFileAndArray) {
  test::TempDir dir("body");
  writeNpz(dir / "tiny.npz", tinyModel());
  EXPECT_EQ(BodyModel::load(dir / "tiny.npz").vertexCount(), 4);

  auto variant = [&](const std::string& name, auto&& change) {
    auto a = tinyModel();
    change(a);
    writeNpz(dir / name, a);
    return dir / name;
  };
  expectLoadError(variant("missing.npz", [](auto& a) { a.erase("posedirs"), a.erase("f"); }),
                  "missing array(s) f, posedirs");
  expectLoadError(variant("weights_shape.npz",
                          [](auto& a) {
                            a["weights"] = NpyArray(NpyDType::of<double>(), {4, 23});
                          }),
                  "'weights'");
  expectLoadError(variant("few_betas.npz",
                          [](auto& a) {
                            a["shapedirs"] = NpyArray(NpyDType::of<double>(), {4, 3, 8});
                          }),
                  "fewer than 10");
  expectLoadError(variant("regressor.npz",
                          [](auto& a) {
                            a["J_regressor"] = NpyArray(NpyDType::of<double>(), {4, 24});
                          }),
                  "'J_regressor'");
  expectLoadError(variant("nan.npz",
                          [](auto& a) {
                            std::vector<double> vt(12, 0.0);
                            vt[4] = std::nan("");
                            a["v_template"] = NpyArray::fromValues<double>({4, 3}, vt);
                          }),
                  "'v_template'");
  expectLoadError(variant("face_index.npz",
                          [](auto& a) {
                            std::vector<std::int32_t> f = {0, 1, 4};
                            a["f"] = NpyArray::fromValues<std::int32_t>({1, 3}, f);
                          }),
                  "'f'");
  expectLoadError(variant("weights_sum.npz",
                          [](auto& a) {
                            a["weights"] = NpyArray(NpyDType::of<double>(), {4, 24});
                          }),
                  "sums to");
  expectLoadError(variant("kintree.npz",
                          [](auto& a) {
                            std::vector<std::int64_t> kt(48, 0);
                            for (int j = 0; j < 24; ++j) kt[24 + j] = j;
                            kt[5] = 9;  // parent after child
                            a["kintree_table"] = NpyArray::fromValues<std::int64_t>({2, 24}, kt);
                          }),
                  "kintree_table");
  expectLoadError(dir / "absent.npz", "open");
  // A converter that kept J_regressor as a scipy sparse matrix writes a pickled object.
  auto good = tinyModel();
  good.erase("J_regressor");
  writeNpz(dir / "object_base.npz", good);
  const auto r = test::runPython(R"(
import numpy as np
d = ')" + dir.path().string() + R"('
a = dict(np.load(d + '/object_base.npz'))
a['J_regressor'] = np.array([{'sparse': True}], dtype=object)
np.savez(d + '/object.npz', **a)
print('OK')
)");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  expectLoadError(dir / "object.npz", "dense array");
}
