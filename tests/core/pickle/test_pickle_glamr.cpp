// The real GLAMR result (protocol 3, int dict keys, float32/float64/bool/int64 arrays,
// numpy scalars) checked against what Python prints for the same file.

#include <gtest/gtest.h>

#include <sstream>

#include "core/pickle/pickle.h"
#include "test_support.h"

namespace s4d::py {
namespace {

TEST(PickleGlamr, ShapesAndValuesMatchPython) {
  const auto path = test::sharedTestData() / "smpl" / "glamr_running_seed1.pkl";
  const Value root = readPickle(path);
  const View v(root, path.string());
  const auto r = test::runPython(
      "import pickle\n"
      "d = pickle.load(open('" +
      path.string() +
      "', 'rb'))\n"
      "p = d['person_data'][0]\n"
      "print(d['seq_len'], len(d), len(p))\n"
      "print(repr(float(p['smpl_pose'][5, 7])), repr(float(p['smpl_pose'][-1, -1])))\n"
      "print(repr(float(p['smpl_beta'][0, 3])), repr(float(d['cam_pose'][10, 1, 3])))\n"
      "print(repr(float(p['kp_2d'][100, 25, 1])), int(p['fr_end']), "
      "int(p['exist_frames'].sum()))\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::istringstream py(r.output);
  std::int64_t seqLen;
  std::size_t topKeys, personKeys;
  double pose57, poseLast, beta03, cam1013, kp, frEnd, exist;
  py >> seqLen >> topKeys >> personKeys >> pose57 >> poseLast >> beta03 >> cam1013 >> kp >> frEnd >>
      exist;
  ASSERT_TRUE(py) << r.output;

  EXPECT_EQ(v.at("seq_len").toInt(), seqLen);
  EXPECT_EQ(v.dict().size(), topKeys);
  const View person = v.at("person_data").atKey(Value(0));
  EXPECT_EQ(person.path(), "person_data[0]");
  EXPECT_EQ(person.dict().size(), personKeys);

  const auto pose = person.at("smpl_pose").numbers<double>({seqLen, 69});
  EXPECT_EQ(person.at("smpl_pose").array().dtype, DType::Float32);
  EXPECT_EQ(pose[5 * 69 + 7], pose57);
  EXPECT_EQ(pose.back(), poseLast);
  EXPECT_EQ(person.at("smpl_beta").numbers<double>({-1, 10})[3], beta03);
  EXPECT_EQ(v.at("cam_pose").numbers<double>({-1, 4, 4})[10 * 16 + 1 * 4 + 3], cam1013);
  const auto kp2d = person.at("kp_2d").numbers<double>({seqLen, 26, 2});
  EXPECT_EQ(person.at("kp_2d").array().dtype, DType::Float64);
  EXPECT_EQ(kp2d[(100 * 26 + 25) * 2 + 1], kp);
  EXPECT_TRUE(person.at("fr_end").value().isScalar());
  EXPECT_EQ(person.at("fr_end").toInt(), static_cast<std::int64_t>(frEnd));
  const auto exists = person.at("exist_frames").numbers<std::int64_t>({seqLen});
  EXPECT_EQ(person.at("exist_frames").array().dtype, DType::Bool);
  std::int64_t sum = 0;
  for (const auto e : exists) sum += e;
  EXPECT_EQ(sum, static_cast<std::int64_t>(exist));
  EXPECT_EQ(person.at("frame2ind").atKey(Value(202)).toInt(), 202);
  EXPECT_TRUE(person.at("scale").isNone());
  EXPECT_EQ(v.at("cam_inv_rot_residual").array().shape, (std::vector<std::int64_t>{0, 6}));
  EXPECT_EQ(person.at("smpl_orient_world").numbers<float>({seqLen, 3}).size(), 3u * seqLen);

  // The checks name the file and the key path.
  try {
    person.at("smpl_pose").numbers<double>({-1, 72});
    FAIL() << "expected a shape error";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.problem(), "person_data[0].smpl_pose: expected shape (N,72), got (" +
                               std::to_string(seqLen) + ",69)");
  }
  try {
    person.at("no_such_key");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.problem(), "person_data[0].no_such_key: missing key");
  }
}

}  // namespace
}  // namespace s4d::py
