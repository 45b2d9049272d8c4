#include "core/body/body_parts.h"

#include <algorithm>
#include <limits>

namespace s4d {

int smplJointIndex(std::string_view name) {
  for (int j = 0; j < 24; ++j)
    if (kSmplJointNames[j] == name) return j;
  return -1;
}

namespace {

void footSets(const BodyModel& model, int ankle, int foot, const FootVertexOptions& o,
              std::vector<int>& heel, std::vector<int>& toe) {
  const VertexMatrix& v = model.vTemplate();
  std::vector<int> members;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    Eigen::Index best;
    model.weights().row(i).maxCoeff(&best);
    if (best == ankle || best == foot) members.push_back(int(i));
  }
  if (members.empty()) return;
  double yMin = std::numeric_limits<double>::infinity();
  for (int i : members) yMin = std::min(yMin, v(i, 1));
  std::vector<int> sole;
  double zMin = std::numeric_limits<double>::infinity(), zMax = -zMin;
  for (int i : members)
    if (v(i, 1) <= yMin + o.soleHeight) {
      sole.push_back(i);
      zMin = std::min(zMin, v(i, 2));
      zMax = std::max(zMax, v(i, 2));
    }
  const double length = zMax - zMin;
  for (int i : sole) {
    if (v(i, 2) <= zMin + o.heelFraction * length) heel.push_back(i);
    if (v(i, 2) >= zMax - o.toeFraction * length) toe.push_back(i);
  }
}

}  // namespace

FootVertexSets findFootVertices(const BodyModel& model, const FootVertexOptions& options) {
  FootVertexSets s;
  footSets(model, smpl_joint::kLeftAnkle, smpl_joint::kLeftFoot, options, s.leftHeel, s.leftToe);
  footSets(model, smpl_joint::kRightAnkle, smpl_joint::kRightFoot, options, s.rightHeel,
           s.rightToe);
  return s;
}

}  // namespace s4d
