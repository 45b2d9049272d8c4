// readSmplMotionNpz: files numpy writes (the layout of mocap_data/<seq>_second.npz), the
// round trip with writeSmplMotionNpz, and bad files as FormatErrors naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/base/error.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/npz/npz.h"
#include "test_support.h"

namespace s4d {
namespace {

void expectFormatError(const std::filesystem::path& path, const std::string& problem) {
  try {
    mocap::readSmplMotionNpz(path);
    FAIL() << "no error for " << path;
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.filename().string()), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
  }
}

TEST(SmplMotionNpz, ReadsWhatNumpyWrites) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no numpy";
  test::TempDir dir("npzread");
  const auto path = dir.path() / "m.npz";
  const auto r = test::runPython(
      "import numpy as np\n"
      "p = np.arange(3 * 72, dtype=np.float32).reshape(3, 72) / 100\n"
      "t = np.array([[1, 2, 3], [4, 5, 6], [7, 8, 9.5]])\n"
      "np.savez('" +
      path.string() +
      "', poses=p, trans=t, betas=np.linspace(0, 0.9, 10),"
      " mocap_framerate=np.float64(120))\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const SmplMotion m = mocap::readSmplMotionNpz(path);
  ASSERT_EQ(m.poses.size(), 3u);
  EXPECT_FLOAT_EQ(float(m.poses[2][71]), float(215) / 100);
  EXPECT_DOUBLE_EQ(m.trans[2].z(), 9.5);
  EXPECT_DOUBLE_EQ(m.betas[9], 0.9);
  EXPECT_DOUBLE_EQ(m.framerate, 120.0);
}

TEST(SmplMotionNpz, RoundTripsTheWriterAndDefaultsTo100Hz) {
  test::TempDir dir("npzround");
  SmplMotion m;
  m.poses.resize(4);
  m.trans.resize(4);
  for (int i = 0; i < 4; ++i) {
    m.poses[i].fill(0.01 * i);
    m.trans[i] = Eigen::Vector3d(i, -i, 0.5 * i);
  }
  m.betas.fill(0.25);
  m.framerate = 60;
  mocap::writeSmplMotionNpz(dir.path() / "a.npz", m);
  const SmplMotion back = mocap::readSmplMotionNpz(dir.path() / "a.npz");
  ASSERT_EQ(back.poses.size(), 4u);
  EXPECT_EQ(back.poses[3], m.poses[3]);
  EXPECT_EQ(back.trans[2], m.trans[2]);
  EXPECT_EQ(back.betas, m.betas);
  EXPECT_EQ(back.framerate, 60.0);
  // Without mocap_framerate: the IMU suit's 100 Hz.
  NpzWriter w(dir.path() / "b.npz");
  const std::vector<double> p(72, 0.0), t(3, 1.0);
  w.add("poses", NpyArray::fromValues<double>({1, 72}, p));
  w.add("trans", NpyArray::fromValues<double>({1, 3}, t));
  w.close();
  EXPECT_EQ(mocap::readSmplMotionNpz(dir.path() / "b.npz").framerate, 100.0);
}

TEST(SmplMotionNpz, BadFilesAreFormatErrors) {
  test::TempDir dir("npzbad");
  const std::vector<double> p(2 * 72, 0.0), t3(3 * 3, 0.0), t2(2 * 3, 0.0);
  {
    NpzWriter w(dir.path() / "notrans.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 72}, p));
    w.close();
  }
  expectFormatError(dir.path() / "notrans.npz", "trans");
  {
    NpzWriter w(dir.path() / "lengths.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 72}, p));
    w.add("trans", NpyArray::fromValues<double>({3, 3}, t3));
    w.close();
  }
  EXPECT_THROW(mocap::readSmplMotionNpz(dir.path() / "lengths.npz"), FormatError);
  {
    std::vector<double> nan = p;
    nan[5] = std::nan("");
    NpzWriter w(dir.path() / "nan.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 72}, nan));
    w.add("trans", NpyArray::fromValues<double>({2, 3}, t2));
    w.close();
  }
  EXPECT_THROW(mocap::readSmplMotionNpz(dir.path() / "nan.npz"), FormatError);
  {
    NpzWriter w(dir.path() / "rate.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 72}, p));
    w.add("trans", NpyArray::fromValues<double>({2, 3}, t2));
    w.add("mocap_framerate", NpyArray::fromValues<double>({}, std::vector<double>{-5.0}));
    w.close();
  }
  expectFormatError(dir.path() / "rate.npz", "mocap_framerate");
  std::ofstream(dir.path() / "garbage.npz") << "PK not really";
  EXPECT_THROW(mocap::readSmplMotionNpz(dir.path() / "garbage.npz"), FormatError);
}

}  // namespace
}  // namespace s4d
