// LBS cross-checked against the SMPL equations written in numpy (Debian's /usr/bin/python3),
// on the procedural model and on a random dense model that Python writes itself.
#include <gtest/gtest.h>

#include <random>

#include "body_test_util.h"
#include "core/body/lbs.h"
#include "core/npz/npz.h"
#include "test_support.h"

using namespace s4d;

namespace {

// Reads model.npz and motion.npz, writes result.npz with verts (N,V,3) and joints (N,24,3).
const char* kNumpyLbs = R"(
import numpy as np, sys
d = sys.argv[1] if len(sys.argv) > 1 else '%DIR%'
m = np.load(d + '/model.npz')
mo = np.load(d + '/motion.npz')

def rod(r):
    th = np.linalg.norm(r)
    K = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    if th < 1e-12:
        return np.eye(3) + K
    K = K / th
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K

vt = m['v_template'].astype(np.float64)
sd = m['shapedirs'][:, :, :10].astype(np.float64)
pd = m['posedirs'].astype(np.float64)
jr = m['J_regressor'].astype(np.float64)
w = m['weights'].astype(np.float64)
parents = m['kintree_table'][0].astype(np.int64)
vs = vt + sd.dot(mo['betas'])
J = jr.dot(vs)
verts, joints = [], []
for pose, trans in zip(mo['poses'], mo['trans']):
    R = [rod(pose[3 * i:3 * i + 3]) for i in range(24)]
    feat = np.concatenate([(R[i] - np.eye(3)).ravel() for i in range(1, 24)])
    vp = vs + pd.dot(feat)
    G = np.zeros((24, 4, 4))
    for i in range(24):
        L = np.eye(4)
        L[:3, :3] = R[i]
        L[:3, 3] = J[i] if i == 0 else J[i] - J[parents[i]]
        G[i] = L if i == 0 else G[parents[i]] @ L
    joints.append(G[:, :3, 3] + trans)
    A = G.copy()
    A[:, :3, 3] -= np.einsum('jab,jb->ja', G[:, :3, :3], J)
    T = np.einsum('vj,jab->vab', w, A)
    verts.append(np.einsum('vab,vb->va', T[:, :3, :3], vp) + T[:, :3, 3] + trans)
np.savez(d + '/result.npz', verts=np.array(verts), joints=np.array(joints))
print('OK')
)";

// A random dense model in the SMPL layout: float32 arrays, 16 shape directions, a uint32
// kintree_table with SMPL's 4294967295 root, weights dense over all 24 joints.
const char* kRandomModel = R"(
import numpy as np
d = '%DIR%'
rng = np.random.default_rng(5)
V, F = 400, 700
parents = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21]
kt = np.array([[4294967295] + parents[1:], list(range(24))], dtype=np.uint32)
jr = rng.random((24, V))
jr /= jr.sum(1, keepdims=True)
wt = rng.random((V, 24)) ** 4
wt /= wt.sum(1, keepdims=True)
np.savez_compressed(d + '/model.npz',
    v_template=rng.normal(0, 0.5, (V, 3)).astype(np.float32),
    f=rng.integers(0, V, (F, 3)).astype(np.int64),
    J_regressor=jr, weights=wt,
    shapedirs=rng.normal(0, 0.01, (V, 3, 16)),
    posedirs=rng.normal(0, 0.01, (V, 3, 207)).astype(np.float32),
    kintree_table=kt)
print('OK')
)";

std::string withDir(std::string script, const std::filesystem::path& dir) {
  script.replace(script.find("%DIR%"), 5, dir.string());
  return script;
}

SmplMotion randomMotion(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.6);
  SmplMotion m;
  for (double& b : m.betas) b = n(rng);
  for (int i = 0; i < frames; ++i) {
    SmplPose p;
    for (double& v : p) v = n(rng);
    m.poses.push_back(p);
    m.trans.emplace_back(n(rng), n(rng), n(rng));
  }
  m.poses[0][3 * 5] = 1e-14;  // a nearly-zero rotation on one joint
  return m;
}

void writeMotion(const SmplMotion& m, const std::filesystem::path& path) {
  std::vector<double> poses, trans;
  for (const auto& p : m.poses) poses.insert(poses.end(), p.begin(), p.end());
  for (const auto& t : m.trans) trans.insert(trans.end(), t.data(), t.data() + 3);
  std::map<std::string, NpyArray> arrays;
  arrays["poses"] = NpyArray::fromValues<double>({m.poses.size(), 72}, poses);
  arrays["trans"] = NpyArray::fromValues<double>({m.trans.size(), 3}, trans);
  arrays["betas"] = NpyArray::fromValues<double>({10}, m.betas);
  writeNpz(path, arrays);
}

void compareWithNumpy(const BodyModel& model, const test::TempDir& dir) {
  const SmplMotion motion = randomMotion(6, 11);
  writeMotion(motion, dir / "motion.npz");
  const auto r = test::runPython(withDir(kNumpyLbs, dir.path()));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const NpzReader result(dir / "result.npz");
  const std::vector<double> verts = result.read("verts").toDoubles();
  const std::vector<double> joints = result.read("joints").toDoubles();
  const MotionMeshes mine = evaluateMotion(model, motion, {.threads = 2, .batchFrames = 4});
  const std::size_t V = model.vertexCount();
  ASSERT_EQ(verts.size(), 6 * V * 3);
  double worstV = 0, worstJ = 0;
  for (std::size_t f = 0; f < 6; ++f) {
    for (std::size_t i = 0; i < V * 3; ++i)
      worstV = std::max(worstV, std::abs(mine.vertices[f].data()[i] - verts[f * V * 3 + i]));
    for (std::size_t i = 0; i < 72; ++i)
      worstJ = std::max(worstJ, std::abs(mine.joints[f].data()[i] - joints[f * 72 + i]));
  }
  EXPECT_LT(worstV, 1e-9);
  EXPECT_LT(worstJ, 1e-9);
}

}  // namespace

TEST(LbsNumpy, ProceduralModelMatchesNumpyLbs) {
  test::TempDir dir("lbs");
  test::proceduralModel().save(dir / "model.npz");
  compareWithNumpy(BodyModel::load(dir / "model.npz"), dir);
}

TEST(LbsNumpy, RandomDenseModelWrittenByPythonMatchesNumpyLbs) {
  test::TempDir dir("lbs");
  const auto r = test::runPython(withDir(kRandomModel, dir.path()));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const BodyModel model = BodyModel::load(dir / "model.npz");
  EXPECT_EQ(model.vertexCount(), 400);
  EXPECT_EQ(model.faceCount(), 700);
  EXPECT_EQ(model.parents()[0], -1);
  EXPECT_EQ(model.parents()[23], 21);
  EXPECT_EQ(model.skinEntries().size(), 400u * 24u);
  compareWithNumpy(model, dir);
}
