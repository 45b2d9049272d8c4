// APE / RPE on the real TUM fr1/xyz and KITTI 00 files (evo's test data) against a small
// independent numpy implementation of evo's definitions.

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "core/eval/ape.h"
#include "core/eval/rpe.h"
#include "core/eval/trajectory_association.h"
#include "core/formats/trajectory_io.h"
#include "test_support.h"

namespace s4d::eval {
namespace {

const char* kNumpyEvo = R"PY(
import sys, numpy as np
def quat_to_r(q):  # x y z w
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1-2*(y*y+z*z), 2*(x*y-z*w), 2*(x*z+y*w)],
                     [2*(x*y+z*w), 1-2*(x*x+z*z), 2*(y*z-x*w)],
                     [2*(x*z-y*w), 2*(y*z+x*w), 1-2*(x*x+y*y)]])
def load(path, fmt):
    a = np.loadtxt(path, comments='#')
    T = np.tile(np.eye(4), (len(a), 1, 1))
    if fmt == 'tum':
        for i, r in enumerate(a):
            T[i, :3, :3] = quat_to_r(r[4:8]); T[i, :3, 3] = r[1:4]
        return a[:, 0], T
    T[:, :3, :] = a.reshape(-1, 3, 4)
    # The studio's reader projects the printed (slightly non-orthonormal) matrices onto the
    # nearest rotation; evo keeps them raw (RPE differs from evo by ~1e-8 m, 6e-4 deg here).
    u, _, vt = np.linalg.svd(T[:, :3, :3])
    T[:, :3, :3] = u @ vt
    return np.arange(len(a), dtype=float), T
def umeyama(x, y, scale):  # x, y: 3 x n
    n = x.shape[1]; mx = x.mean(1); my = y.mean(1)
    sx = ((x - mx[:, None])**2).sum() / n
    cov = (y - my[:, None]) @ (x - mx[:, None]).T / n
    u, d, vt = np.linalg.svd(cov)
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0: s[2, 2] = -1
    r = u @ s @ vt
    c = np.trace(np.diag(d) @ s) / sx if scale else 1.0
    return r, my - c * r @ mx, c
def stats(e):
    return [np.sqrt(np.mean(e**2)), e.mean(), np.median(e), e.std(), e.min(), e.max(), (e**2).sum(), len(e)]
fmt, ref_path, est_path = sys.argv[1:4]
tr, Tr = load(ref_path, fmt); te, Te = load(est_path, fmt)
if fmt == 'tum':  # evo nearest_time association; the estimate is shorter here
    long_t, short_t = (te, tr) if len(te) > len(tr) else (tr, te)
    li, si = [], []
    for k, s in enumerate(short_t):
        d = np.abs(long_t - s); j = int(np.argmin(d))
        if d[j] <= 0.01: li.append(j); si.append(k)
    if len(te) > len(tr): Tr, Te = Tr[si], Te[li]
    else: Tr, Te = Tr[li], Te[si]
out = [len(Tr)]
for mode in ['none', 'se3', 'sim3']:
    E = Te.copy()
    if mode != 'none':
        r, t, c = umeyama(E[:, :3, 3].T, Tr[:, :3, 3].T, mode == 'sim3')
        E[:, :3, 3] *= c
        A = np.eye(4); A[:3, :3] = r; A[:3, 3] = t
        E = A @ E
        out += [c]
    e = np.linalg.norm(E[:, :3, 3] - Tr[:, :3, 3], axis=1)
    out += stats(e)
# RPE delta 1 frame, translation, no alignment, and angle in degrees
inv = np.linalg.inv
Q = inv(Tr[:-1]) @ Tr[1:]; P = inv(Te[:-1]) @ Te[1:]
Er = inv(Q) @ P
out += stats(np.linalg.norm(Er[:, :3, 3], axis=1))
ang = np.degrees(np.arccos(np.clip((np.trace(Er[:, :3, :3], axis1=1, axis2=2) - 1) / 2, -1, 1)))
out += stats(ang)
print(' '.join('%.17g' % v for v in out))
)PY";

std::vector<double> runNumpy(const std::string& fmt, const std::filesystem::path& ref,
                             const std::filesystem::path& est) {
  const std::string script = std::string("import sys\nsys.argv = ['x', '") + fmt + "', '" +
                             ref.string() + "', '" + est.string() + "']\n" + kNumpyEvo;
  const test::CommandResult r = test::runPython(script);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  std::istringstream in(r.output);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

void expectStats(const ErrorStatistics& s, const std::vector<double>& v, std::size_t at,
                 const char* what) {
  ASSERT_GE(v.size(), at + 8) << what;
  const double tol = 1e-9 * (1 + v[at + 5]);
  EXPECT_NEAR(s.rmse, v[at], tol) << what;
  EXPECT_NEAR(s.mean, v[at + 1], tol) << what;
  EXPECT_NEAR(s.median, v[at + 2], tol) << what;
  EXPECT_NEAR(s.std, v[at + 3], tol) << what;
  EXPECT_NEAR(s.min, v[at + 4], tol) << what;
  EXPECT_NEAR(s.max, v[at + 5], tol) << what;
  EXPECT_NEAR(s.sse, v[at + 6], tol * (1 + v[at + 6])) << what;
  EXPECT_EQ(s.count, static_cast<std::size_t>(v[at + 7])) << what;
}

void crossCheck(const std::string& fmt, const std::filesystem::path& ref,
                const std::filesystem::path& est, TrajectoryFormat format) {
  ASSERT_TRUE(test::pythonWithNumpyAvailable());
  const std::vector<double> v = runNumpy(fmt, ref, est);
  ASSERT_EQ(v.size(), 1u + 8 + 9 + 9 + 8 + 8) << "numpy output";
  Trajectory r = readTrajectory(ref, format), e = readTrajectory(est, format);
  if (format == TrajectoryFormat::Tum) {
    AssociatedTrajectories a = associateByTime(r, e);
    r = std::move(a.reference);
    e = std::move(a.estimate);
  }
  ASSERT_EQ(r.size(), static_cast<std::size_t>(v[0]));
  ApeOptions o;
  expectStats(computeApe(r, e, o).statistics, v, 1, "APE none");
  o.alignment.mode = TrajectoryAlignment::Se3;
  ApeResult se3 = computeApe(r, e, o);
  EXPECT_NEAR(v[9], 1.0, 1e-15);
  expectStats(se3.statistics, v, 10, "APE se3");
  o.alignment.mode = TrajectoryAlignment::Sim3;
  ApeResult sim3 = computeApe(r, e, o);
  EXPECT_NEAR(sim3.alignment.scale, v[18], 1e-9);
  expectStats(sim3.statistics, v, 19, "APE sim3");
  expectStats(computeRpe(r, e).statistics, v, 27, "RPE trans");
  RpeOptions ro;
  ro.relation = PoseRelation::RotationAngleDeg;
  const RpeResult angle = computeRpe(r, e, ro);
  // arccos in the script loses digits near 0; compare to 1e-6 deg.
  EXPECT_NEAR(angle.statistics.mean, v[36], 1e-6);
  EXPECT_NEAR(angle.statistics.max, v[40], 1e-6);
}

TEST(TrajectoryNumpyCrossCheck, TumFr1XyzRgbdslam) {
  const auto d = test::sharedTestData() / "trajectories/tum_fr1_xyz";
  crossCheck("tum", d / "freiburg1_xyz-groundtruth.txt", d / "freiburg1_xyz-rgbdslam.txt",
             TrajectoryFormat::Tum);
}

TEST(TrajectoryNumpyCrossCheck, Kitti00OrbSlam) {
  const auto d = test::sharedTestData() / "trajectories/kitti_00";
  crossCheck("kitti", d / "KITTI_00_gt.txt", d / "KITTI_00_ORB.txt", TrajectoryFormat::Kitti);
}

}  // namespace
}  // namespace s4d::eval
