#include "core/eval/glamr_import.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/pickle/pickle_reader.h"
#include "core/pickle/view.h"

namespace s4d::eval {
namespace {

std::vector<double> finiteNumbers(const py::View& v, const std::vector<std::int64_t>& shape) {
  std::vector<double> values = v.numbers<double>(shape);
  for (const double x : values)
    if (!std::isfinite(x)) v.fail("contains NaN or infinite values");
  return values;
}

}  // namespace

SmplMotion readGlamrMotion(const std::filesystem::path& path, const GlamrImportOptions& options) {
  const std::string file = path.string();
  const py::Value root = py::readPickle(path);
  const py::View top(root, file);
  if (top.kind() != py::Kind::Dict) top.fail("expected a dict (a GLAMR result)");
  const py::View persons = top.at("person_data");
  if (persons.kind() != py::Kind::Dict) persons.fail("expected a dict of persons");
  if (!persons.dict().find(py::Value(static_cast<std::int64_t>(options.person))))
    persons.fail("has no person " + std::to_string(options.person));
  const py::View person = persons.atKey(py::Value(static_cast<std::int64_t>(options.person)));

  const py::View poseView = person.at("smpl_pose");
  const std::vector<double> body = finiteNumbers(poseView, {-1, 69});
  const std::size_t n = body.size() / 69;
  const std::int64_t rows = static_cast<std::int64_t>(n);
  if (n == 0) poseView.fail("has no frames");
  const std::vector<double> orient = finiteNumbers(person.at("smpl_orient_world"), {rows, 3});
  const std::vector<double> trans = finiteNumbers(person.at("root_trans_world"), {rows, 3});
  const py::View betaView = person.at("smpl_beta");
  // One (10,) shape or one per frame.
  const py::Tensor<double> betaTensor = betaView.tensor<double>();
  const std::vector<double>& betas = betaTensor.values;
  for (const double x : betas)
    if (!std::isfinite(x)) betaView.fail("contains NaN or infinite values");
  std::size_t betaRows = 0;
  if (betaTensor.shape.size() == 1 && betaTensor.shape[0] == 10) {
    betaRows = 1;
  } else if (betaTensor.shape.size() == 2 && betaTensor.shape[1] == 10 &&
             betaTensor.shape[0] == rows) {
    betaRows = n;
  } else {
    betaView.fail("expected shape (10,) or (" + std::to_string(n) + ",10), got " +
                  py::shapeToString(betaTensor.shape));
  }

  SmplMotion m;
  m.poses.resize(n);
  m.trans.resize(n);
  m.times.resize(n);
  m.framerate = options.framerate;
  m.gender = options.gender;
  for (std::size_t f = 0; f < n; ++f) {
    SmplPose& p = m.poses[f];
    for (int k = 0; k < 3; ++k) p[k] = orient[3 * f + k];
    for (int k = 0; k < 69; ++k) p[3 + k] = body[69 * f + k];
    m.trans[f] = Eigen::Vector3d(trans[3 * f], trans[3 * f + 1], trans[3 * f + 2]);
    m.times[f] = options.framerate > 0 ? static_cast<double>(f) / options.framerate : 0.0;
  }
  if (options.betasFrame >= 0) {
    const std::size_t f = static_cast<std::size_t>(options.betasFrame);
    if (f >= betaRows)
      throw InvalidArgument("GLAMR import: betas frame " + std::to_string(f) + " of " +
                            std::to_string(betaRows));
    for (int k = 0; k < 10; ++k) m.betas[k] = betas[10 * f + k];
  } else {
    for (std::size_t f = 0; f < betaRows; ++f)
      for (int k = 0; k < 10; ++k) m.betas[k] += betas[10 * f + k];
    for (double& b : m.betas) b /= static_cast<double>(betaRows);
  }
  return m;
}

}  // namespace s4d::eval
