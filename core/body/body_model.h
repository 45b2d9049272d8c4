#pragma once
// The SMPL body model in its .npz layout (FORMATS.md): v_template (V,3), f (F,3),
// J_regressor (24,V), weights (V,24), shapedirs (V,3,B>=10; the first 10 are used),
// posedirs (V,3,207), kintree_table (2,24). V and F are whatever the file has.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace s4d {

using VertexMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using FaceMatrix = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using JointMatrix = Eigen::Matrix<double, 24, 3, Eigen::RowMajor>;

class BodyModel {
 public:
  static constexpr int kJoints = 24;
  static constexpr int kBetas = 10;
  static constexpr int kPoseFeatures = 207;  // 23 body joints x (R - I), row-major 3x3

  // The arrays, already converted: shapedirs and posedirs have one row per vertex
  // coordinate (row 3v+c is vertex v, axis c), as numpy's (V,3,B) reshaped to (3V,B).
  struct Arrays {
    VertexMatrix vTemplate;
    FaceMatrix faces;
    Eigen::MatrixXd jointRegressor;  // 24 x V
    Eigen::MatrixXd weights;         // V x 24, rows sum to 1
    Eigen::MatrixXd shapedirs;       // 3V x 10
    Eigen::MatrixXd posedirs;        // 3V x 207 (moved into padded storage by the model)
    std::array<int, 24> parents{};   // parents[0] = -1, parents[j] < j
  };

  // Reads and validates an SMPL-layout .npz. Throws FormatError(path, ...) naming any
  // missing or misshaped array, bad face indices, NaNs or weights that do not sum to 1.
  static BodyModel load(const std::filesystem::path& path);
  // Validates `arrays` (throws FormatError(source, ...) like load()).
  explicit BodyModel(Arrays arrays, std::string source = "<memory>");
  // Writes the model as .npz in the same layout (float64; f uint32; kintree_table int64
  // with -1 for the root), readable by numpy and by load().
  void save(const std::filesystem::path& path, bool compressed = true) const;

  int vertexCount() const { return static_cast<int>(a_.vTemplate.rows()); }
  int faceCount() const { return static_cast<int>(a_.faces.rows()); }
  const VertexMatrix& vTemplate() const { return a_.vTemplate; }
  const FaceMatrix& faces() const { return a_.faces; }
  const Eigen::MatrixXd& jointRegressor() const { return a_.jointRegressor; }
  const Eigen::MatrixXd& weights() const { return a_.weights; }
  const Eigen::MatrixXd& shapedirs() const { return a_.shapedirs; }
  // 3V x 207 view of the pose blend shapes (stored padded for the skinning kernel).
  using PoseDirsView =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                 Eigen::OuterStride<>>;
  PoseDirsView posedirs() const;
  // Row-major 3V x 208 (last column zero), as poseBlendOffsets() takes it.
  const double* posedirsPadded() const { return posedirsPadded_.data(); }
  const std::array<int, 24>& parents() const { return a_.parents; }
  const std::string& source() const { return source_; }

  // Non-zero entries only, for fast regression and skinning.
  struct SparseEntry {
    int index;  // vertex (regressor) or joint (weights)
    double weight;
  };
  const std::vector<SparseEntry>& regressorRow(int joint) const { return regressor_[joint]; }
  // Skinning weights of vertex v: skinEntries()[skinOffsets()[v] .. skinOffsets()[v+1]).
  const std::vector<SparseEntry>& skinEntries() const { return skin_; }
  const std::vector<int>& skinOffsets() const { return skinOffsets_; }

 private:
  void validateAndIndex();
  Arrays a_;
  std::string source_;
  std::array<std::vector<SparseEntry>, 24> regressor_;
  std::vector<SparseEntry> skin_;
  std::vector<int> skinOffsets_;
  std::vector<double> posedirsPadded_;
};

}  // namespace s4d
