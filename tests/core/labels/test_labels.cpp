// <seq>_labels.pkl written by Python the way the SLOPER4D tools write it, read in C++;
// C++-written labels checked key by key in Python; C++ round trips.

#include <gtest/gtest.h>

#include <fstream>

#include "core/labels/labels.h"
#include "core/pickle/pickle.h"
#include "test_support.h"

namespace s4d::labels {
namespace {

// N = 4 LiDAR frames, 3 video frames; values are closed-form so C++ can check them.
const char* kWriteLabels = R"PY(
import pickle, sys
import numpy as np
N = 4
data = {
    'frame_num': list(range(10, 10 + N)), 'framerate': 20.0, 'total_frames': 3,
    'first_person': {
        'lidar_traj': np.array([[i, i + .1, i + .2, i + .3, 0, 0, 0, 1, 100 + i / 20] for i in range(N)]),
        'pose': (np.arange(N * 72, dtype=np.float32) / 100).reshape(N, 72),
        'mocap_trans': np.arange(N * 3, dtype=np.float64).reshape(N, 3),
        'beta': np.zeros(10, dtype=np.float32), 'gender': 'female',
    },
    'second_person': {
        'beta': np.linspace(0, 0.9, 10), 'gender': 'male',
        'pose': np.full((N, 72), 0.25, dtype=np.float32),
        'mocap_trans': np.ones((N, 3)), 'trans': np.ones((N, 3)) * 2,
        'point_clouds': [np.arange(6, dtype=np.float32).reshape(2, 3), np.zeros((0, 3), np.float32), np.ones((1, 3), np.float32)],
        'point_frame': np.array([10, 11, 13]),
        'opt_pose': np.full((N, 72), 0.5, dtype=np.float32), 'opt_trans': np.ones((N, 3)) * 3,
        'studio_unknown': 'kept',
    },
    'RGB_info': {'width': 1920, 'height': 1080, 'fps': 29.97,
                 'intrinsics': [599.6, 599.5, 971.8, 540.6], 'dist': [-0.003, 0.003, 0.0, 0.0, -0.002],
                 'lidar2cam': np.eye(4)[None]},
    'RGB_frames': {
        'file_basename': ['%.6f.jpg' % (i / 29.97) for i in range(3)],
        'lidar_tstamps': [100.0, 100.05, 100.1],
        'bbox': [[], [10.0, 20.0, 30.5, 40.5], np.array([1.0, 2.0, 3.0, 4.0])],
        'skel_2d': [[], np.arange(51, dtype=np.float64).reshape(17, 3), []],
        'cam_pose': [np.eye(4) for _ in range(3)],
    },
    'extra_top_level': {'anything': [1, 2, 3]},
}
pickle.dump(data, open(sys.argv[1], 'wb'), protocol=int(sys.argv[2]))
)PY";

std::filesystem::path writeWithPython(const test::TempDir& dir, int protocol) {
  const auto script = dir / "write.py";
  { std::ofstream(script) << kWriteLabels; }
  const auto path = dir / ("seq_labels_p" + std::to_string(protocol) + ".pkl");
  const auto r = test::runCommand(std::string("/usr/bin/python3 ") + script.string() + " " +
                                  path.string() + " " + std::to_string(protocol));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  return path;
}

TEST(Labels, ReadsWhatPythonWroteWithExactValues) {
  test::TempDir dir("labels-read");
  for (int protocol : {2, 4}) {
    const Labels l = readLabels(writeWithPython(dir, protocol));
    EXPECT_EQ(l.frameNum, (std::vector<std::int64_t>{10, 11, 12, 13}));
    EXPECT_EQ(l.framerate, 20.0);
    EXPECT_EQ(l.totalFrames, 3);
    ASSERT_EQ(l.firstPerson.lidarTraj.size(), 4u);
    EXPECT_EQ(l.firstPerson.lidarTraj[2][1], 2.1);
    EXPECT_EQ(l.firstPerson.lidarTraj[3][8], 100 + 3 / 20.0);
    EXPECT_EQ(l.firstPerson.motion.poses[1][5],
              static_cast<double>(static_cast<float>(77 / 100.0)));
    EXPECT_EQ(l.firstPerson.motion.trans[3], Eigen::Vector3d(9, 10, 11));
    EXPECT_EQ(l.firstPerson.motion.gender, "female");
    EXPECT_EQ(l.secondPerson.motion.betas[9], 0.9);
    EXPECT_EQ(l.secondPerson.motion.poses[0][71], 0.25);
    EXPECT_EQ(l.secondPerson.trans[1], Eigen::Vector3d(2, 2, 2));
    ASSERT_EQ(l.secondPerson.pointClouds.size(), 3u);
    EXPECT_EQ(l.secondPerson.pointClouds[0][1], Eigen::Vector3f(3, 4, 5));
    EXPECT_TRUE(l.secondPerson.pointClouds[1].empty());
    EXPECT_EQ(l.secondPerson.pointFrame, (std::vector<std::int64_t>{10, 11, 13}));
    ASSERT_TRUE(l.secondPerson.optPose.has_value());
    EXPECT_EQ((*l.secondPerson.optPose)[3][0], 0.5);
    EXPECT_EQ((*l.secondPerson.optTrans)[0].z(), 3.0);
    EXPECT_FALSE(l.secondPerson.manualPose.has_value());
    ASSERT_TRUE(l.rgbInfo.has_value());
    EXPECT_EQ(l.rgbInfo->camera.width, 1920);
    EXPECT_EQ(l.rgbInfo->camera.fx, 599.6);
    EXPECT_EQ(l.rgbInfo->camera.dist[4], -0.002);
    EXPECT_TRUE(l.rgbInfo->lidarToCameraNested);
    EXPECT_EQ(l.rgbInfo->lidarToCamera, Eigen::Matrix4d::Identity());
    ASSERT_TRUE(l.rgbFrames.has_value());
    EXPECT_EQ(l.rgbFrames->fileBasename[1], "0.033367.jpg");
    EXPECT_FALSE(l.rgbFrames->bbox[0].has_value());
    EXPECT_EQ(l.rgbFrames->bbox[1]->x2, 30.5);
    EXPECT_EQ(l.rgbFrames->bbox[2]->y1, 2.0);
    EXPECT_FALSE(l.rgbFrames->skel2d[0].has_value());
    EXPECT_EQ((*l.rgbFrames->skel2d[1])[16].confidence, 50.0);
    EXPECT_EQ(l.arrayDTypes.at("second_person.pose"), py::DType::Float32);
  }
}

TEST(Labels, WrittenFileLoadsInPythonWithEveryKeyShapeAndDType) {
  test::TempDir dir("labels-write");
  Labels l = readLabels(writeWithPython(dir, 4));
  l.secondPerson.motion.poses[2][3] = 1.25;
  l.rgbFrames->bbox[0] = Box2d{5, 6, 7, 8};
  const auto out = dir / "out_labels.pkl";
  writeLabels(out, l);
  const auto r = test::runPython(
      "import pickle, numpy as np\n"
      "d = pickle.load(open('" +
      out.string() +
      "', 'rb'))\n"
      "assert list(d.keys()) == ['frame_num', 'framerate', 'total_frames', 'first_person', "
      "'second_person', 'RGB_info', 'RGB_frames', 'extra_top_level'], list(d.keys())\n"
      "assert d['frame_num'] == [10, 11, 12, 13] and d['framerate'] == 20.0 and d['total_frames'] "
      "== 3\n"
      "fp, sp = d['first_person'], d['second_person']\n"
      "assert fp['lidar_traj'].shape == (4, 9) and fp['lidar_traj'].dtype == np.float64\n"
      "assert fp['pose'].shape == (4, 72) and fp['pose'].dtype == np.float32\n"
      "assert fp['beta'].dtype == np.float32 and fp['gender'] == 'female'\n"
      "assert sp['pose'].dtype == np.float32 and sp['pose'][2, 3] == 1.25 and sp['pose'][0, 0] == "
      "0.25\n"
      "assert sp['trans'].shape == (4, 3) and sp['mocap_trans'].dtype == np.float64\n"
      "assert [c.shape for c in sp['point_clouds']] == [(2, 3), (0, 3), (1, 3)]\n"
      "assert all(c.dtype == np.float32 for c in sp['point_clouds'])\n"
      "assert sp['point_clouds'][0].tolist() == [[0, 1, 2], [3, 4, 5]]\n"
      "assert sp['point_frame'].tolist() == [10, 11, 13] and sp['point_frame'].dtype == np.int64\n"
      "assert sp['studio_unknown'] == 'kept'\n"
      "assert sp['opt_pose'].shape == (4, 72) and sp['opt_trans'][0].tolist() == [3, 3, 3]\n"
      "ri = d['RGB_info']\n"
      "assert ri['width'] == 1920 and ri['fps'] == 29.97 and ri['lidar2cam'].shape == (1, 4, 4)\n"
      "assert ri['intrinsics'] == [599.6, 599.5, 971.8, 540.6] and len(ri['dist']) == 5\n"
      "rf = d['RGB_frames']\n"
      "assert rf['file_basename'][2] == '0.066733.jpg' and rf['lidar_tstamps'] == [100.0, 100.05, "
      "100.1]\n"
      "assert rf['bbox'][0].tolist() == [5, 6, 7, 8] and rf['bbox'][1].tolist() == [10, 20, 30.5, "
      "40.5]\n"
      "assert rf['skel_2d'][0] == [] and rf['skel_2d'][1].shape == (17, 3) and rf['skel_2d'][2] == "
      "[]\n"
      "assert all(p.shape == (4, 4) for p in rf['cam_pose'])\n"
      "assert d['extra_top_level'] == {'anything': [1, 2, 3]}\n"
      "print('ok')\n");
  EXPECT_EQ(r.output, "ok\n");
}

TEST(Labels, CppRoundTripIsEqual) {
  test::TempDir dir("labels-rt");
  const Labels a = readLabels(writeWithPython(dir, 3));
  writeLabels(dir / "a.pkl", a);
  const Labels b = readLabels(dir / "a.pkl");
  writeLabels(dir / "b.pkl", b);
  EXPECT_EQ(py::readPickle(dir / "a.pkl"), py::readPickle(dir / "b.pkl"));
  EXPECT_EQ(b.secondPerson.motion.poses, a.secondPerson.motion.poses);
  EXPECT_EQ(b.firstPerson.lidarTraj, a.firstPerson.lidarTraj);
  EXPECT_EQ(b.rgbFrames->camPose, a.rgbFrames->camPose);
  EXPECT_EQ(b.arrayDTypes, a.arrayDTypes);
}

std::string problemAfter(const std::string& edit) {
  test::TempDir dir("labels-bad");
  const auto path = dir / "bad_labels.pkl";
  const auto script = dir / "write.py";
  std::string text = kWriteLabels;
  text.replace(text.find("pickle.dump("), 0, edit + "\n");
  { std::ofstream(script) << text; }
  const auto r =
      test::runCommand("/usr/bin/python3 " + script.string() + " " + path.string() + " 4");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  try {
    readLabels(path);
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), path.string());
    return e.problem();
  }
  return "no error";
}

TEST(Labels, BadFilesNameTheKey) {
  EXPECT_EQ(problemAfter("data['second_person']['pose'] = np.zeros((N, 69))"),
            "second_person.pose: expected shape (N,72), got (4,69)");
  EXPECT_EQ(problemAfter("del data['first_person']['lidar_traj']"),
            "first_person.lidar_traj: missing key");
  EXPECT_EQ(problemAfter("data['framerate'] = 'fast'"), "framerate: expected a number, got str");
  EXPECT_EQ(problemAfter("data['second_person']['mocap_trans'] = np.ones((3, 3))"),
            "second_person.mocap_trans: has 3 rows, pose has 4");
  EXPECT_EQ(problemAfter("data['RGB_frames']['bbox'][1] = [1, 2, 3]"),
            "RGB_frames.bbox[1]: expected shape (4,), got (3,)");
  EXPECT_EQ(problemAfter("data['second_person']['point_clouds'][0] = np.zeros((2, 2))"),
            "second_person.point_clouds[0]: expected shape (N,3), got (2,2)");
  EXPECT_EQ(problemAfter("data['second_person']['point_frame'] = [1]"),
            "second_person.point_frame: has 1 entries, point_clouds has 3");
  EXPECT_EQ(problemAfter("data['first_person']['pose'][0, 0] = np.nan"),
            "no error");  // the scanning person's body is data the studio does not use
  // checkLabels, the one verdict every command reaches: the performer's motion, the
  // trajectory and frame_num must hold what they index.
  EXPECT_EQ(problemAfter("data['second_person']['pose'][2, 5] = np.nan"),
            "second_person.pose: row 2 is NaN or infinite");
  EXPECT_EQ(problemAfter("data['second_person']['mocap_trans'][1, 0] = np.inf"),
            "second_person.mocap_trans: row 1 is NaN or infinite");
  EXPECT_EQ(problemAfter("data['first_person']['lidar_traj'][3, 8] = np.nan"),
            "first_person.lidar_traj: row 3 is NaN or infinite");
  EXPECT_EQ(problemAfter("data['frame_num'] = [0, 1, -2, 3]"),
            "frame_num: entry 2 is -2, a negative frame index");
  EXPECT_EQ(problemAfter("data['frame_num'] = [0, 2, 1, 3]"),
            "frame_num: not increasing at entry 2 (2 then 1)");
  EXPECT_EQ(problemAfter("data['frame_num'] = [0, 1]"),
            "first_person.lidar_traj: 4 rows for the 2 entries of frame_num");
}

}  // namespace
}  // namespace s4d::labels
