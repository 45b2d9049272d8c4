// BodyModel: loading, validation and saving of the SMPL .npz layout.
#include "core/body/body_model.h"

#include <cmath>

#include "core/base/error.h"
#include "core/body/pose_blend.h"
#include "core/npz/npz.h"

namespace s4d {
namespace {

constexpr const char* kRequired[] = {"v_template", "f",        "J_regressor",  "weights",
                                     "shapedirs",  "posedirs", "kintree_table"};

// Dense (rows x cols) double matrix from a C-order array of that many elements.
Eigen::MatrixXd toMatrix(const NpyArray& a, Eigen::Index rows, Eigen::Index cols) {
  const std::vector<double> v = a.toDoubles();
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(v.data(), rows, cols);
}

}  // namespace

BodyModel BodyModel::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  const NpzReader npz(path);
  std::string missing;
  for (const char* name : kRequired)
    if (!npz.contains(name)) missing += std::string(missing.empty() ? "" : ", ") + name;
  if (!missing.empty())
    throw FormatError(file, "not an SMPL model: missing array(s) " + missing +
                                " (an SMPL .npz holds v_template, f, J_regressor, weights, "
                                "shapedirs, posedirs, kintree_table)");
  auto readNumeric = [&](const char* name) {
    NpyArray a;
    try {
      a = npz.read(name);
    } catch (const FormatError& e) {
      if (e.problem().find("'|O'") == std::string::npos) throw;
      throw FormatError(file, e.problem() +
                                  "; the array is a pickled Python object (a scipy "
                                  "sparse matrix?): save it as a dense array, e.g. "
                                  "np.asarray(x.todense())");
    }
    a.expectFinite();
    return a;
  };
  Arrays arrays;
  const NpyArray vt = readNumeric("v_template");
  vt.expectShape({-1, 3});
  const Eigen::Index V = static_cast<Eigen::Index>(vt.dim(0));
  if (V == 0) throw FormatError(file, "array 'v_template': the model has no vertices");
  arrays.vTemplate = toMatrix(vt, V, 3);

  const NpyArray f = readNumeric("f");
  f.expectShape({-1, 3});
  const std::vector<double> fv = f.toDoubles();
  arrays.faces.resize(static_cast<Eigen::Index>(f.dim(0)), 3);
  for (std::size_t i = 0; i < fv.size(); ++i) {
    if (fv[i] < 0 || fv[i] >= static_cast<double>(V) || fv[i] != std::floor(fv[i]))
      throw FormatError(file, "array 'f': face " + std::to_string(i / 3) + " has vertex index " +
                                  std::to_string(fv[i]) + ", outside 0.." + std::to_string(V - 1));
    arrays.faces.data()[i] = static_cast<std::int32_t>(fv[i]);
  }

  const NpyArray jr = readNumeric("J_regressor");
  jr.expectShape({kJoints, V});
  arrays.jointRegressor = toMatrix(jr, kJoints, V);

  const NpyArray w = readNumeric("weights");
  w.expectShape({V, kJoints});
  arrays.weights = toMatrix(w, V, kJoints);

  const NpyArray sd = readNumeric("shapedirs");
  sd.expectShape({V, 3, -1});
  if (sd.dim(2) < kBetas)
    throw FormatError(file, "array 'shapedirs': shape " + sd.shapeString() + " has fewer than " +
                                std::to_string(kBetas) + " shape directions");
  const Eigen::MatrixXd allDirs = toMatrix(sd, 3 * V, static_cast<Eigen::Index>(sd.dim(2)));
  arrays.shapedirs = allDirs.leftCols(kBetas);

  const NpyArray pd = readNumeric("posedirs");
  pd.expectShape({V, 3, kPoseFeatures});
  arrays.posedirs = toMatrix(pd, 3 * V, kPoseFeatures);

  const NpyArray kt = npz.read("kintree_table");
  kt.expectShape({2, kJoints});
  const std::vector<std::int64_t> k = kt.toInt64s();
  for (int j = 0; j < kJoints; ++j) {
    if (k[kJoints + j] != j)
      throw FormatError(file, "array 'kintree_table': row 1 must list joints 0..23 in order");
    arrays.parents[j] = j == 0 ? -1 : static_cast<int>(k[j]);
  }
  return BodyModel(std::move(arrays), file);
}

BodyModel::BodyModel(Arrays arrays, std::string source)
    : a_(std::move(arrays)), source_(std::move(source)) {
  validateAndIndex();
}

void BodyModel::validateAndIndex() {
  const Eigen::Index V = a_.vTemplate.rows();
  auto shapeError = [&](const char* name, Eigen::Index r, Eigen::Index c, const std::string& want) {
    throw FormatError(source_, std::string("array '") + name + "': shape (" + std::to_string(r) +
                                   ", " + std::to_string(c) + ") but expected " + want);
  };
  if (V == 0) throw FormatError(source_, "array 'v_template': the model has no vertices");
  if (a_.jointRegressor.rows() != kJoints || a_.jointRegressor.cols() != V)
    shapeError("J_regressor", a_.jointRegressor.rows(), a_.jointRegressor.cols(), "(24, V)");
  if (a_.weights.rows() != V || a_.weights.cols() != kJoints)
    shapeError("weights", a_.weights.rows(), a_.weights.cols(), "(V, 24)");
  if (a_.shapedirs.rows() != 3 * V || a_.shapedirs.cols() != kBetas)
    shapeError("shapedirs", a_.shapedirs.rows(), a_.shapedirs.cols(), "(3V, 10)");
  if (a_.posedirs.rows() != 3 * V || a_.posedirs.cols() != kPoseFeatures)
    shapeError("posedirs", a_.posedirs.rows(), a_.posedirs.cols(), "(3V, 207)");
  if ((a_.faces.array() < 0).any() || (a_.faces.array() >= V).any())
    throw FormatError(source_, "array 'f': a face index is outside the vertex range");
  for (int j = 1; j < kJoints; ++j)
    if (a_.parents[j] < 0 || a_.parents[j] >= j)
      throw FormatError(source_, "array 'kintree_table': joint " + std::to_string(j) +
                                     " has parent " + std::to_string(a_.parents[j]) +
                                     " (parents must precede their children)");
  a_.parents[0] = -1;

  posedirsPadded_.assign(std::size_t(3 * V) * kPoseFeatureStride, 0.0);
  for (Eigen::Index r = 0; r < 3 * V; ++r)
    for (int k = 0; k < kPoseFeatures; ++k)
      posedirsPadded_[std::size_t(r) * kPoseFeatureStride + k] = a_.posedirs(r, k);
  a_.posedirs.resize(0, 0);

  for (int j = 0; j < kJoints; ++j) {
    regressor_[j].clear();
    for (Eigen::Index v = 0; v < V; ++v)
      if (a_.jointRegressor(j, v) != 0.0)
        regressor_[j].push_back({static_cast<int>(v), a_.jointRegressor(j, v)});
  }
  skin_.clear();
  skinOffsets_.assign(1, 0);
  skinOffsets_.reserve(V + 1);
  for (Eigen::Index v = 0; v < V; ++v) {
    double sum = 0;
    for (int j = 0; j < kJoints; ++j) {
      const double w = a_.weights(v, j);
      sum += w;
      if (w != 0.0) skin_.push_back({j, w});
    }
    if (!(std::abs(sum - 1.0) < 1e-3))
      throw FormatError(source_, "array 'weights': row " + std::to_string(v) + " sums to " +
                                     std::to_string(sum) + ", not 1");
    skinOffsets_.push_back(static_cast<int>(skin_.size()));
  }
}

BodyModel::PoseDirsView BodyModel::posedirs() const {
  return PoseDirsView(posedirsPadded_.data(), 3 * a_.vTemplate.rows(), kPoseFeatures,
                      Eigen::OuterStride<>(kPoseFeatureStride));
}

void BodyModel::save(const std::filesystem::path& path, bool compressed) const {
  const Eigen::Index V = a_.vTemplate.rows();
  const auto u = [](Eigen::Index n) { return static_cast<std::uint64_t>(n); };
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  auto dense = [](const auto& m, std::vector<std::uint64_t> shape) {
    const RowMajor r = m;
    return NpyArray::fromValues<double>(std::move(shape),
                                        std::span<const double>(r.data(), r.size()));
  };
  NpzWriter out(path,
                {.compression = compressed ? NpzCompression::kDeflated : NpzCompression::kStored});
  out.add("v_template", dense(a_.vTemplate, {u(V), 3}));
  std::vector<std::uint32_t> f(a_.faces.data(), a_.faces.data() + a_.faces.size());
  out.add("f", NpyArray::fromValues<std::uint32_t>({u(a_.faces.rows()), 3}, f));
  out.add("J_regressor", dense(a_.jointRegressor, {24, u(V)}));
  out.add("weights", dense(a_.weights, {u(V), 24}));
  out.add("shapedirs", dense(a_.shapedirs, {u(V), 3, kBetas}));
  out.add("posedirs", dense(posedirs(), {u(V), 3, kPoseFeatures}));
  std::vector<std::int64_t> kt(48);
  for (int j = 0; j < kJoints; ++j) {
    kt[j] = a_.parents[j];
    kt[kJoints + j] = j;
  }
  out.add("kintree_table", NpyArray::fromValues<std::int64_t>({2, 24}, kt));
  out.close();
}

}  // namespace s4d
