// dataset_params.json: files written by Python's json read in C++ with exact values,
// C++-written files checked in Python, round trips keeping unknown keys, bad input.

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/labels/dataset_params.h"
#include "test_support.h"

namespace s4d::labels {
namespace {

std::string pyPath(const std::filesystem::path& p) {
  return "r'" + p.string() + "'";
}

void python(const std::string& script) {
  const auto r = test::runPython(script);
  ASSERT_EQ(r.exitCode, 0) << r.output;
}

template <typename F>
std::string formatErrorOf(F&& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "(no FormatError)";
}

// The layout of the public SLOPER4D files, plus keys the studio does not know.
const char* kPythonParams = R"PY(
import json
params = {
    'lidar_sync': [73.15, 190.2], 'mocap_sync': [15.83, 132.88], 'rgb_sync': [40.1],
    'lidar_framerate': 20, 'mocap_framerate': 100.0, 'start': 1423, 'end': 5600.0,
    'gap_frame': [2000, 3100],
    'first_person': {'betas': [0.1 * i for i in range(10)], 'gender': 'male', 'height_cm': 178},
    'second_person': {'betas': [[-0.5] * 10], 'gender': 'female'},
    'RGB_info': {'width': 1920, 'height': 1080, 'fps': 29.97,
                 'intrinsics': [599.628, 599.466, 971.613, 540.258],
                 'dist': [0.003, -0.003, -0.001, 0.004, 0.0],
                 'lidar2cam': [[[0, -1, 0, 0.1], [0, 0, -1, 0.2], [1, 0, 0, 0.3], [0, 0, 0, 1]]],
                 'camera_model': 'GoPro'},
    'tool_version': 'v2', 'notes': {'operator': 'ü'},
}
json.dump(params, open(PATH, 'w'), indent=4)
)PY";

std::filesystem::path writeWithPython(const test::TempDir& dir) {
  const auto path = dir / "dataset_params.json";
  python("PATH = " + pyPath(path) + "\n" + kPythonParams);
  return path;
}

TEST(DatasetParams, ReadsWhatPythonWroteWithExactValues) {
  test::TempDir dir("params-read");
  const DatasetParams p = readDatasetParams(writeWithPython(dir));
  EXPECT_EQ(p.lidarSync, (std::vector<double>{73.15, 190.2}));
  EXPECT_EQ(p.mocapSync, (std::vector<double>{15.83, 132.88}));
  EXPECT_EQ(p.rgbSync, (std::vector<double>{40.1}));
  EXPECT_EQ(p.lidarFramerate, 20.0);
  EXPECT_EQ(p.mocapFramerate, 100.0);
  EXPECT_EQ(p.start, 1423);
  EXPECT_EQ(p.end, 5600);  // an integral float is a frame too
  EXPECT_EQ(p.gapFrame, (std::vector<std::int64_t>{2000, 3100}));
  ASSERT_EQ(p.persons.size(), 2u);
  EXPECT_EQ(p.persons[0].first, "first_person");
  EXPECT_EQ(p.persons[0].second.betas[3], 0.1 * 3);  // Python's repr round-trips exactly
  EXPECT_EQ(p.persons[0].second.gender, "male");
  ASSERT_NE(p.person("second_person"), nullptr);
  EXPECT_EQ(p.person("second_person")->betas, std::vector<double>(10, -0.5));
  EXPECT_EQ(p.person("second_person")->gender, "female");
  EXPECT_EQ(p.person("third_person"), nullptr);
  ASSERT_TRUE(p.rgbInfo);
  const CameraIntrinsics& k = p.rgbInfo->camera;
  EXPECT_EQ(k.width, 1920);
  EXPECT_EQ(k.height, 1080);
  EXPECT_EQ(k.fps, 29.97);
  EXPECT_EQ(k.fx, 599.628);
  EXPECT_EQ(k.cy, 540.258);
  EXPECT_EQ(k.dist[3], 0.004);
  EXPECT_TRUE(p.rgbInfo->lidarToCameraNested);
  EXPECT_EQ(p.rgbInfo->lidarToCamera(0, 1), -1.0);
  EXPECT_EQ(p.rgbInfo->lidarToCamera(2, 3), 0.3);
  EXPECT_EQ(p.rgbInfo->lidarToCamera(3, 3), 1.0);
}

TEST(DatasetParams, NewParametersLoadInPythonWithEveryKey) {
  test::TempDir dir("params-new");
  DatasetParams p;
  p.lidarSync = {1.5, 2.25};
  p.mocapSync = {0.5, 1.25};
  p.rgbSync = {3.0};
  p.lidarFramerate = 20.0;
  p.mocapFramerate = 100.0;
  p.start = 10;
  p.end = 400;
  p.gapFrame = {};
  p.setPerson("second_person", {std::vector<double>(10, 0.125), "male"});
  p.setPerson("first_person", {std::vector<double>(10, -1.0), "female"});
  p.setPerson("second_person", {std::vector<double>(10, 0.25), "male"});  // replaces
  RgbInfo info;
  info.camera.width = 1920;
  info.camera.height = 1080;
  info.camera.fps = 30;
  info.camera.fx = 600.5, info.camera.fy = 601.25, info.camera.cx = 960, info.camera.cy = 540;
  info.camera.dist = {0.1, -0.2, 0.001, -0.002, 0.05};
  info.lidarToCamera(0, 3) = 0.75;
  p.rgbInfo = info;
  const auto path = dir / "dataset_params.json";
  writeDatasetParams(path, p);
  python("import json\nd = json.load(open(" + pyPath(path) + "))\n" + R"PY(
assert list(d.keys()) == ['lidar_sync', 'mocap_sync', 'rgb_sync', 'lidar_framerate',
    'mocap_framerate', 'start', 'end', 'second_person', 'first_person', 'RGB_info'], list(d.keys())
assert d['lidar_sync'] == [1.5, 2.25] and d['mocap_sync'] == [0.5, 1.25] and d['rgb_sync'] == [3.0]
assert d['lidar_framerate'] == 20.0 and d['mocap_framerate'] == 100.0
assert d['start'] == 10 and type(d['start']) is int and d['end'] == 400 and type(d['end']) is int
assert d['second_person'] == {'betas': [0.25] * 10, 'gender': 'male'}, d['second_person']
assert d['first_person'] == {'betas': [-1.0] * 10, 'gender': 'female'}
r = d['RGB_info']
assert (r['width'], r['height'], r['fps']) == (1920, 1080, 30.0)
assert type(r['width']) is int
assert r['intrinsics'] == [600.5, 601.25, 960.0, 540.0]
assert r['dist'] == [0.1, -0.2, 0.001, -0.002, 0.05]
assert r['lidar2cam'] == [[1, 0, 0, 0.75], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], r['lidar2cam']
)PY");
}

TEST(DatasetParams, RoundTripKeepsUnknownKeysOrderAndIntegers) {
  test::TempDir dir("params-roundtrip");
  const auto src = writeWithPython(dir);
  DatasetParams p = readDatasetParams(src);
  const auto same = dir / "same.json";
  writeDatasetParams(same, p);
  python("import json\na = json.load(open(" + pyPath(src) + "))\nb = json.load(open(" +
         pyPath(same) + "))\n" + R"PY(
assert list(a.keys()) == list(b.keys()), (list(a.keys()), list(b.keys()))
a['second_person']['betas'] = a['second_person']['betas'][0]  # the nested row is written flat
a['end'] = int(a['end'])
assert a == b, (a, b)
assert type(b['lidar_framerate']) is int and type(b['mocap_framerate']) is float
assert list(b['RGB_info'].keys())[-1] == 'camera_model'
)PY");

  // Edits: a new sync key, a person removed, a dropped optional; unknown keys still there.
  p.lidarSync.push_back(300.5);
  p.persons.erase(p.persons.begin());
  p.mocapFramerate.reset();
  p.lidarFramerate = 10.0;
  p.rgbInfo->camera.fx = 123.25;
  const auto edited = dir / "edited.json";
  writeDatasetParams(edited, p);
  const DatasetParams back = readDatasetParams(edited);
  EXPECT_EQ(back.lidarSync, p.lidarSync);
  EXPECT_EQ(back.persons.size(), 1u);
  EXPECT_FALSE(back.mocapFramerate);
  EXPECT_EQ(back.rgbInfo->camera.fx, 123.25);
  EXPECT_EQ(back.rgbInfo->lidarToCamera, p.rgbInfo->lidarToCamera);
  python("import json\nb = json.load(open(" + pyPath(edited) + "))\n" + R"PY(
assert 'first_person' not in b and 'mocap_framerate' not in b
assert b['lidar_sync'] == [73.15, 190.2, 300.5] and b['lidar_framerate'] == 10
assert b['tool_version'] == 'v2' and b['notes'] == {'operator': 'ü'}
assert b['RGB_info']['camera_model'] == 'GoPro' and b['RGB_info']['intrinsics'][0] == 123.25
assert len(b['RGB_info']['lidar2cam']) == 1  # still nested 1x4x4
)PY");
}

TEST(DatasetParams, SingleGapFrameAndNullAreAccepted) {
  DatasetParams p = parseDatasetParams(R"({"gap_frame": 17, "start": 3})", "a.json");
  EXPECT_EQ(p.gapFrame, (std::vector<std::int64_t>{17}));
  EXPECT_NE(datasetParamsToJson(p).find("\"gap_frame\": 17"), std::string::npos);
  p = parseDatasetParams(R"({"gap_frame": null})", "b.json");
  EXPECT_TRUE(p.gapFrame.empty());
  EXPECT_TRUE(p.persons.empty());
  EXPECT_FALSE(p.rgbInfo);
}

TEST(DatasetParams, WrongTypesNameFileAndKey) {
  struct Case {
    const char* json;
    const char* key;
  };
  const Case cases[] = {
      {R"({"lidar_sync": 3.5})", "lidar_sync: expected a list"},
      {R"({"mocap_sync": [1.0, "2"]})", "mocap_sync[1]: expected a number"},
      {R"({"rgb_sync": [true]})", "rgb_sync[0]"},
      {R"({"lidar_framerate": "20"})", "lidar_framerate"},
      {R"({"start": 1.5})", "start: expected an integer"},
      {R"({"end": 1e300})", "end"},
      {R"({"gap_frame": ["x"]})", "gap_frame[0]"},
      {R"({"first_person": {"betas": [0, "a"], "gender": "male"}})", "first_person.betas[1]"},
      {R"({"second_person": {"gender": 1}})", "second_person.gender"},
      {R"({"RGB_info": []})", "RGB_info: expected an object"},
      {R"({"RGB_info": {"height": 10, "intrinsics": [1, 1, 1, 1]}})", "RGB_info.width"},
      {R"({"RGB_info": {"width": -5, "height": 1, "intrinsics": [1,1,1,1]}})", "RGB_info.width"},
      {R"({"RGB_info": {"width": 5, "height": 1, "intrinsics": [1, 1, 1]}})",
       "RGB_info.intrinsics: expected 4 numbers, got 3"},
      {R"({"RGB_info": {"width": 5, "height": 1, "intrinsics": [1,1,1,1], "dist": [0]}})",
       "RGB_info.dist"},
      {R"({"RGB_info": {"width": 5, "height": 1, "intrinsics": [1,1,1,1],
           "lidar2cam": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}})",
       "RGB_info.lidar2cam"},
      {R"({"RGB_info": {"width": 5, "height": 1, "intrinsics": [1,1,1,1],
           "lidar2cam": [[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0]]]}})",
       "RGB_info.lidar2cam[0][3]"},
      {R"([1, 2])", "expected a JSON object"},
  };
  for (const Case& c : cases) {
    const std::string msg =
        formatErrorOf([&] { parseDatasetParams(c.json, "seq/dataset_params.json"); });
    EXPECT_EQ(msg.rfind("seq/dataset_params.json: ", 0), 0u) << c.json << " -> " << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.json << " -> " << msg;
  }
}

TEST(DatasetParams, BadJsonIsAFormatError) {
  test::TempDir dir("params-bad");
  // Python's json.dump writes NaN, which is not JSON.
  const auto nan = dir / "nan.json";
  python("import json\njson.dump({'lidar_framerate': float('nan')}, open(" + pyPath(nan) +
         ", 'w'))\n");
  std::string msg = formatErrorOf([&] { readDatasetParams(nan); });
  EXPECT_NE(msg.find(nan.string() + ": invalid JSON"), std::string::npos) << msg;

  const std::string good = readFileText(writeWithPython(dir));
  for (std::size_t keep : {std::size_t{0}, std::size_t{1}, good.size() / 3, good.size() - 3}) {
    const auto cut = dir / ("cut" + std::to_string(keep) + ".json");
    writeFileAtomic(cut, std::string_view(good).substr(0, keep));
    msg = formatErrorOf([&] { readDatasetParams(cut); });
    EXPECT_NE(msg.find(cut.string() + ": invalid JSON"), std::string::npos) << keep << msg;
  }
  // Deep nesting must not overflow the stack, neither parsing nor destroying.
  const std::string deep = "{\"x\": " + std::string(200000, '[') + std::string(200000, ']') + "}";
  EXPECT_NO_THROW(parseDatasetParams(deep, "deep.json"));
  msg = formatErrorOf([&] { parseDatasetParams("{\"x\": " + std::string(200000, '['), "d.json"); });
  EXPECT_NE(msg.find("d.json: invalid JSON"), std::string::npos) << msg;

  const auto missing = dir / "missing.json";
  EXPECT_NE(formatErrorOf([&] { readDatasetParams(missing); }).find(missing.string()),
            std::string::npos);
}

TEST(DatasetParams, WriterRefusesValuesJsonCannotHold) {
  DatasetParams p;
  p.lidarSync = {1.0, std::nan("")};
  EXPECT_THROW(datasetParamsToJson(p), InvalidArgument);
  p.lidarSync = {1.0};
  p.setPerson("second_person", {{}, std::string("\xff\xfe")});
  EXPECT_THROW(datasetParamsToJson(p), InvalidArgument);
}

}  // namespace
}  // namespace s4d::labels
