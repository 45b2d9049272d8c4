// The OpenPose importer: BODY_25 and COCO-18 frame files written here by hand (the layout
// of OpenPose's --write_json output), remapped to COCO-17 and written into a generated
// sequence as COCO results; bad files are FormatErrors naming the file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app/plugins/plugin_runs.h"
#include "core/base/error.h"
#include "core/formats/coco_json.h"
#include "core/project/project_store.h"
#include "plugin_test_env.h"
#include "test_support.h"

namespace s4d::test {
namespace {

const char* kBody25[25] = {
    "Nose", "Neck",    "RShoulder", "RElbow", "RWrist",  "LShoulder", "LElbow", "LWrist", "MidHip",
    "RHip", "RKnee",   "RAnkle",    "LHip",   "LKnee",   "LAnkle",    "REye",   "LEye",   "REar",
    "LEar", "LBigToe", "LSmallToe", "LHeel",  "RBigToe", "RSmallToe", "RHeel"};
const char* kCoco18[18] = {"Nose",   "Neck",   "RShoulder", "RElbow", "RWrist", "LShoulder",
                           "LElbow", "LWrist", "RHip",      "RKnee",  "RAnkle", "LHip",
                           "LKnee",  "LAnkle", "REye",      "LEye",   "REar",   "LEar"};
// COCO-17 joints by the OpenPose names of the same body points.
const char* kCoco17AsOpenPose[17] = {
    "Nose",   "LEye",   "REye", "LEar", "REar",  "LShoulder", "RShoulder", "LElbow", "RElbow",
    "LWrist", "RWrist", "LHip", "RHip", "LKnee", "RKnee",     "LAnkle",    "RAnkle"};

int indexOf(const char* const* names, int count, const char* name) {
  for (int i = 0; i < count; ++i)
    if (std::string(names[i]) == name) return i;
  return -1;
}

// Joint k of person p: x = 100 + 10k + 1000p, y = 50 + 3k, c = 0.5 + 0.01k; joints in
// `missing` are (0, 0, 0) as OpenPose writes an undetected joint.
std::string personJson(int jointCount, int p, int personId, const std::vector<int>& missing) {
  std::ostringstream s;
  s << "{\"person_id\":[" << personId << "],\"pose_keypoints_2d\":[";
  for (int k = 0; k < jointCount; ++k) {
    const bool gone = std::find(missing.begin(), missing.end(), k) != missing.end();
    s << (k ? "," : "") << (gone ? 0.0 : 100 + 10 * k + 1000 * p) << ","
      << (gone ? 0.0 : 50 + 3 * k) << "," << (gone ? 0.0 : 0.5 + 0.01 * k);
  }
  s << "],\"face_keypoints_2d\":[],\"hand_left_keypoints_2d\":[],\"hand_right_keypoints_2d\":[]}";
  return s.str();
}

void writeFrame(const std::filesystem::path& file, const std::vector<std::string>& people) {
  std::ofstream out(file);
  out << "{\"version\":1.3,\"people\":[";
  for (std::size_t i = 0; i < people.size(); ++i) out << (i ? "," : "") << people[i];
  out << "]}";
}

std::filesystem::path frameFile(const std::filesystem::path& dir, int frame) {
  char name[64];
  std::snprintf(name, sizeof name, "clip_%012d_keypoints.json", frame);
  return dir / name;
}

void expectPerson(const Detection& d, const char* const* names, int jointCount, int p,
                  const std::vector<int>& missing) {
  double sum = 0, minX = 1e9, maxX = -1e9;
  int found = 0;
  for (int j = 0; j < 17; ++j) {
    const int k = indexOf(names, jointCount, kCoco17AsOpenPose[j]);
    ASSERT_GE(k, 0);
    const bool gone = std::find(missing.begin(), missing.end(), k) != missing.end();
    EXPECT_NEAR(d.keypoints[j].x, gone ? 0 : 100 + 10 * k + 1000 * p, 1e-3) << kCoco17AsOpenPose[j];
    EXPECT_NEAR(d.keypoints[j].y, gone ? 0 : 50 + 3 * k, 1e-3) << kCoco17AsOpenPose[j];
    EXPECT_NEAR(d.keypoints[j].confidence, gone ? 0 : 0.5 + 0.01 * k, 1e-3) << kCoco17AsOpenPose[j];
    if (!gone) {
      sum += 0.5 + 0.01 * k, ++found;
      minX = std::min(minX, 100.0 + 10 * k + 1000 * p),
      maxX = std::max(maxX, 100.0 + 10 * k + 1000 * p);
    }
  }
  EXPECT_TRUE(d.hasKeypoints);
  EXPECT_NEAR(d.box.x1, minX, 1e-3);
  EXPECT_NEAR(d.box.x2, maxX, 1e-3);
  EXPECT_NEAR(d.score, sum / found, 1e-3);
}

TEST(OpenPoseImport, Body25AndCoco18IntoAGeneratedSequence) {
  TempDir dir("openpose");
  const auto seq = copyOfGeneratedSequence(dir.path());
  const auto input = dir / "openpose_out";
  std::filesystem::create_directories(input);
  // Frame 0: one BODY_25 person with the left eye (16) and right ankle (11) missing.
  writeFrame(frameFile(input, 0), {personJson(25, 0, -1, {16, 11})});
  // Frame 2: nobody. Frame 7: two COCO-18 people, the second tracked as id 4.
  writeFrame(frameFile(input, 2), {});
  writeFrame(frameFile(input, 7), {personJson(18, 0, -1, {}), personJson(18, 1, 4, {3})});

  auto m = loadExamplePlugins();
  auto* importer = m->findDetectionImporter("openpose");
  ASSERT_NE(importer, nullptr);
  m->setSequenceFolder(QString::fromStdString(seq.string()));
  const QString seqDir = QString::fromStdString(seq.string());
  const QString in = QString::fromStdString(input.string());
  // The generated sequence already has detections: kept unless overwriting.
  EXPECT_THROW(app::runDetectionImport(*importer, in, seqDir), InvalidArgument);
  const auto result = app::runDetectionImport(*importer, in, seqDir, {{}, true});
  const auto target = seq / (seq.filename().string() + "_detections_coco.json");
  EXPECT_EQ(result.outPath.toStdString(), target.string());
  EXPECT_TRUE(result.summary.contains("3 detections over 8 frames"))
      << result.summary.toStdString();

  const auto read = readCocoResults(target);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].imageId, 0);
  EXPECT_EQ(read[1].imageId, 7);
  EXPECT_EQ(read[2].imageId, 7);
  expectPerson(read[0].detection, kBody25, 25, 0, {16, 11});
  expectPerson(read[1].detection, kCoco18, 18, 0, {});
  expectPerson(read[2].detection, kCoco18, 18, 1, {3});

  // The plugin noted the import in the sequence's project (its own key space); the
  // manager holds the project open (locked) until it goes.
  m.reset();
  ProjectStore store(ProjectStore::defaultPath(seq));
  const auto note = store.get("plugin.openpose", "last_import");
  ASSERT_TRUE(note.has_value());
  EXPECT_NE(note->find("\"detections\":3"), std::string::npos) << *note;
  EXPECT_NE(note->find("\"body25_files\":1"), std::string::npos) << *note;
}

TEST(OpenPoseImport, BadFilesAreFormatErrorsNamingTheFile) {
  TempDir dir("openpose_bad");
  const auto seq = copyOfGeneratedSequence(dir.path());
  const auto m = loadExamplePlugins();
  auto* importer = m->findDetectionImporter("openpose");
  ASSERT_NE(importer, nullptr);
  const auto out = dir / "out.json";
  struct Case {
    std::string name, text, problem;
  };
  const std::string good = personJson(25, 0, -1, {});
  const std::vector<Case> cases = {
      {"clip_000000000001_keypoints.json", good.substr(0, 40), "not JSON"},
      {"clip_000000000001_keypoints.json", "{\"people\":[{\"pose_keypoints_2d\":[1,2,3]}]}",
       "3 numbers, expected 75"},
      {"clip_000000000001_keypoints.json", "{\"people\":[{\"pose_keypoints_2d\":[NaN, 1, 2]}]}",
       "not JSON"},
      {"clip_000000000001_keypoints.json", "{\"version\":1.3}", "no \"people\" list"},
      {"clip_000000000001_keypoints.json", "{\"people\":[{\"pose_keypoints_2d\":\"x\"}]}",
       "people[0].pose_keypoints_2d"},
      {"clip_keypoints.json", "{\"people\":[" + good + "]}", "no frame number"},
  };
  // Non-numbers inside the keypoints.
  std::string withString = "{\"people\":[" + good + "]}";
  withString.replace(withString.find("[100,") + 1, 3, "\"a\"");
  std::vector<Case> all = cases;
  all.push_back({"clip_000000000001_keypoints.json", withString,
                 "pose_keypoints_2d[0]: expected a finite number"});
  for (const Case& c : all) {
    const auto input = dir / ("in_" + std::to_string(&c - all.data()));
    std::filesystem::create_directories(input);
    std::ofstream(input / c.name) << c.text;
    try {
      app::runDetectionImport(*importer, QString::fromStdString(input.string()),
                              QString::fromStdString(seq.string()),
                              {QString::fromStdString(out.string()), true});
      ADD_FAILURE() << "accepted: " << c.text.substr(0, 60);
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.name), std::string::npos) << what;
      EXPECT_NE(what.find(c.problem), std::string::npos) << what;
    }
  }
  // An empty folder and a missing one.
  const auto empty = dir / "empty";
  std::filesystem::create_directories(empty);
  EXPECT_THROW(app::runDetectionImport(*importer, QString::fromStdString(empty.string()),
                                       QString::fromStdString(seq.string()),
                                       {QString::fromStdString(out.string()), true}),
               FormatError);
  EXPECT_THROW(app::runDetectionImport(*importer, QString::fromStdString((dir / "nope").string()),
                                       QString::fromStdString(seq.string()),
                                       {QString::fromStdString(out.string()), true}),
               FormatError);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace s4d::test
