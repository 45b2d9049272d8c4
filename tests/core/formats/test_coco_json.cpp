#include <gtest/gtest.h>

#include <map>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/formats/coco_json.h"
#include "format_test_util.h"
#include "test_support.h"

using namespace s4d;

namespace {

std::filesystem::path cocoData(const std::string& name) {
  return test::sharedTestData() / "coco" / name;
}

}  // namespace

// Expected values from Python's json module on the same files.
TEST(CocoKeypoints, ReadsRealGroundTruth) {
  const CocoKeypointsFile f = readCocoKeypoints(cocoData("test_coco.json"));
  ASSERT_EQ(f.images.size(), 4u);
  EXPECT_EQ(f.images[0].id, 785);
  EXPECT_EQ(f.images[0].fileName, "000000000785.jpg");
  EXPECT_EQ(f.images[0].width, 640);
  EXPECT_EQ(f.images[0].height, 425);
  ASSERT_EQ(f.categories.size(), 1u);
  const CocoCategory& person = f.categories[0];
  EXPECT_EQ(person.id, 1);
  EXPECT_EQ(person.name, "person");
  ASSERT_EQ(person.keypointNames.size(), 17u);
  EXPECT_EQ(person.keypointNames[0], "nose");
  EXPECT_EQ(person.keypointNames[16], "right_ankle");
  ASSERT_EQ(person.skeleton.size(), 19u);
  EXPECT_EQ(person.skeleton[0], (std::array<int, 2>{15, 13}));  // [16, 14] 1-based
  EXPECT_EQ(person.skeleton[18], (std::array<int, 2>{4, 6}));   // [5, 7]

  ASSERT_EQ(f.annotations.size(), 14u);
  std::map<std::int64_t, int> perImage;
  for (const auto& a : f.annotations) ++perImage[a.imageId];
  EXPECT_EQ(perImage,
            (std::map<std::int64_t, int>{{785, 1}, {40083, 3}, {196141, 5}, {197388, 5}}));
  // Frames are the ranks of the image ids: 785 -> 0, 40083 -> 1, 196141 -> 2, 197388 -> 3.
  for (const auto& a : f.annotations) {
    const int expected = a.imageId == 785      ? 0
                         : a.imageId == 40083  ? 1
                         : a.imageId == 196141 ? 2
                                               : 3;
    EXPECT_EQ(a.detection.frame, expected);
  }
  const CocoAnnotation& first = f.annotations[0];
  EXPECT_EQ(first.id, 442619);
  EXPECT_EQ(first.numKeypoints, 17);
  EXPECT_DOUBLE_EQ(first.area, 27789.11055);
  EXPECT_DOUBLE_EQ(first.detection.box.x1, 280.79);
  EXPECT_DOUBLE_EQ(first.detection.box.x2, 280.79 + 218.7);
  EXPECT_DOUBLE_EQ(first.detection.box.y2, 44.73 + 346.68);
  ASSERT_TRUE(first.detection.hasKeypoints);
  EXPECT_DOUBLE_EQ(first.detection.keypoints[0].x, 367);
  EXPECT_DOUBLE_EQ(first.detection.keypoints[0].y, 81);
  EXPECT_DOUBLE_EQ(first.detection.keypoints[0].confidence, 2);
  EXPECT_DOUBLE_EQ(first.detection.keypoints[16].x, 396);
  EXPECT_DOUBLE_EQ(first.detection.keypoints[16].y, 341);
  // Annotation 1202706 (image 40083) has no visible keypoints.
  const auto it = std::find_if(f.annotations.begin(), f.annotations.end(),
                               [](const CocoAnnotation& a) { return a.id == 1202706; });
  ASSERT_NE(it, f.annotations.end());
  EXPECT_EQ(it->numKeypoints, 0);
  EXPECT_DOUBLE_EQ(it->detection.box.width(), 10.69);
  EXPECT_FALSE(it->isCrowd);
}

TEST(CocoKeypoints, UsesAGivenFrameMapAndRefusesUnknownImages) {
  CocoReadOptions options;
  options.frameOfImage = {{785, 10}, {40083, 20}, {196141, 30}, {197388, 40}};
  const CocoKeypointsFile f = readCocoKeypoints(cocoData("test_coco.json"), options);
  EXPECT_EQ(f.annotations[0].detection.frame, 10);
  options.frameOfImage.erase(40083);
  test::expectFormatError([&] { readCocoKeypoints(cocoData("test_coco.json"), options); },
                          cocoData("test_coco.json"), {"image_id", "40083", "frame map"});
}

TEST(CocoResults, ReadsRealDetectionResults) {
  const auto r = readCocoResults(cocoData("test_coco_det_AP_H_56.json"));
  ASSERT_EQ(r.size(), 118u);
  std::map<std::int64_t, int> perImage;
  for (const auto& x : r) ++perImage[x.imageId];
  EXPECT_EQ(perImage,
            (std::map<std::int64_t, int>{{785, 22}, {40083, 26}, {196141, 33}, {197388, 37}}));
  EXPECT_EQ(r[0].imageId, 785);
  EXPECT_EQ(r[0].detection.frame, 0);
  EXPECT_DOUBLE_EQ(r[0].detection.score, 0.9999731779098511);
  EXPECT_DOUBLE_EQ(r[0].detection.box.x1, 277.1183158543966);
  EXPECT_DOUBLE_EQ(r[0].detection.box.y2, 45.699667786163765 + 333.5602652943344);
  EXPECT_FALSE(r[0].detection.hasKeypoints);
  EXPECT_EQ(r.back().detection.frame, 2);  // image 196141
}

TEST(CocoResults, ReadsRealKeypointResultsAndBoundsVisibleKeypoints) {
  const auto r =
      readCocoResults(cocoData("person_keypoints_val2014_fakekeypoints100_results.json"));
  ASSERT_EQ(r.size(), 125u);
  EXPECT_EQ(r[0].imageId, 136);
  EXPECT_EQ(r[0].detection.frame, 0);  // smallest of the 47 image ids
  EXPECT_DOUBLE_EQ(r[0].detection.score, 0.897);
  ASSERT_TRUE(r[0].detection.hasKeypoints);
  EXPECT_DOUBLE_EQ(r[0].detection.keypoints[1].x, 20.25);
  EXPECT_DOUBLE_EQ(r[0].detection.keypoints[1].confidence, 0);
  int maxFrame = 0;
  for (const auto& x : r) maxFrame = std::max(maxFrame, x.detection.frame);
  EXPECT_EQ(maxFrame, 46);
  // Last entry (image 1292): only (11, 233) and (5, 343) have v = 2.
  const Box2d& b = r.back().detection.box;
  EXPECT_EQ(r.back().imageId, 1292);
  EXPECT_DOUBLE_EQ(b.x1, 5);
  EXPECT_DOUBLE_EQ(b.y1, 233);
  EXPECT_DOUBLE_EQ(b.x2, 11);
  EXPECT_DOUBLE_EQ(b.y2, 343);
}

TEST(CocoResults, WriterRoundTripsAndPythonReadsTheFile) {
  test::TempDir dir;
  const auto in =
      readCocoResults(cocoData("person_keypoints_val2014_fakekeypoints100_results.json"));
  const auto file = dir / "results.json";
  writeCocoResults(file, in);
  const auto back = readCocoResults(file);
  ASSERT_EQ(back.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(back[i].imageId, in[i].imageId);
    EXPECT_EQ(back[i].detection.frame, in[i].detection.frame);
    EXPECT_DOUBLE_EQ(back[i].detection.score, in[i].detection.score);
    for (int j = 0; j < kCocoJointCount; ++j) {
      EXPECT_NEAR(back[i].detection.keypoints[j].x, in[i].detection.keypoints[j].x, 5e-4);
      EXPECT_EQ(back[i].detection.keypoints[j].confidence, in[i].detection.keypoints[j].confidence);
    }
    EXPECT_NEAR(back[i].detection.box.x2, in[i].detection.box.x2, 1e-3);
  }
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no /usr/bin/python3";
  const auto py = test::runPython(
      "import json\n"
      "r = json.load(open('" +
      file.string() +
      "'))\n"
      "assert isinstance(r, list) and len(r) == 125\n"
      "e = r[-1]\n"
      "assert e['image_id'] == 1292 and e['category_id'] == 1 and e['score'] == 0.787\n"
      "assert len(e['keypoints']) == 51 and e['keypoints'][27:30] == [11, 233, 2]\n"
      "assert e['bbox'] == [5, 233, 6, 110], e['bbox']\n"
      "print('ok')\n");
  EXPECT_EQ(py.exitCode, 0) << py.output;
  EXPECT_NE(py.output.find("ok"), std::string::npos) << py.output;
}

TEST(CocoResults, DetectionsPairWithImageIds) {
  std::vector<Detection> dets(2);
  dets[0].frame = 1;
  dets[0].box = {10, 20, 40.5, 80.25};
  dets[0].score = 0.5;
  dets[1].frame = 0;
  const auto results = cocoResultsFromDetections(dets, {1001, 1002}, 1);
  EXPECT_EQ(results[0].imageId, 1002);
  EXPECT_EQ(results[1].imageId, 1001);
  test::TempDir dir;
  CocoResultsWriteOptions boxesOnly;
  boxesOnly.writeKeypoints = false;
  writeCocoResults(dir / "d.json", results, boxesOnly);
  EXPECT_EQ(readFileText(dir / "d.json"),
            "[{\"image_id\":1002,\"category_id\":1,\"bbox\":[10.0,20.0,30.5,60.25],\"score\":0.5},"
            "{\"image_id\":1001,\"category_id\":1,\"bbox\":[0.0,0.0,0.0,0.0],\"score\":1.0}]");
  dets[0].frame = 2;
  EXPECT_THROW(cocoResultsFromDetections(dets, {1001, 1002}), InvalidArgument);
}

TEST(CocoJson, BadJsonAndWrongTypesNameFileAndPath) {
  test::TempDir dir;
  const auto file = dir / "bad.json";
  auto gt = [&](const std::string& text, std::initializer_list<std::string> parts) {
    test::writeText(file, text);
    test::expectFormatError([&] { readCocoKeypoints(file); }, file, parts);
  };
  auto res = [&](const std::string& text, std::initializer_list<std::string> parts) {
    test::writeText(file, text);
    test::expectFormatError([&] { readCocoResults(file); }, file, parts);
  };
  const std::string images = "{\"images\":[{\"id\":5}],\"annotations\":[";
  gt("{\"images\":[{\"id\":5}], \"annotations\": [", {"invalid JSON"});  // truncated
  gt("", {"invalid JSON"});
  gt("[]", {"top level", "expected an object"});
  gt("{\"annotations\":[]}", {"images: missing"});
  gt("{\"images\":{},\"annotations\":[]}", {"images: expected an array, got object"});
  gt(images + "{\"id\":1,\"image_id\":5,\"category_id\":1,\"bbox\":\"wide\"}]}",
     {"annotations[0].bbox: expected an array, got string"});
  gt(images + "{\"id\":1,\"image_id\":5,\"category_id\":1,\"bbox\":[1,2,3]}]}",
     {"annotations[0].bbox", "4 values"});
  gt(images + "{\"id\":1,\"image_id\":6,\"category_id\":1,\"bbox\":[1,2,3,4]}]}",
     {"annotations[0].image_id", "6 is not in images"});
  gt(images + "{\"id\":1,\"image_id\":5,\"category_id\":1.5,\"bbox\":[1,2,3,4]}]}",
     {"annotations[0].category_id", "integer"});
  gt(images +
         "{\"id\":1,\"image_id\":5,\"category_id\":1,\"bbox\":[1,2,3,4],\"keypoints\":[1,2]}]}",
     {"annotations[0].keypoints", "51 values"});
  std::string kp = "[1,2,2";
  for (int i = 1; i < 17; ++i) kp += i == 4 ? ",\"x\",2,2" : ",1,2,2";
  gt(images + "{\"id\":1,\"image_id\":5,\"category_id\":1,\"bbox\":[1,2,3,4],\"keypoints\":" + kp +
         "]}]}",
     {"annotations[0].keypoints[12]: expected a number, got string"});
  gt("{\"images\":[],\"annotations\":[],\"categories\":[{\"id\":1,\"keypoints\":[\"a\"],"
     "\"skeleton\":[[1,2]]}]}",
     {"categories[0].skeleton[0][1]", "outside 1..1"});
  res("{}", {"top level", "expected an array"});
  res("[{\"image_id\":1,\"score\":0.5}]", {"[0]", "bbox", "keypoints"});
  res("[{\"image_id\":1,\"bbox\":[1,2,3,4]}]", {"[0].score: missing"});
  res("[{\"image_id\":\"1\",\"bbox\":[1,2,3,4],\"score\":1}]",
      {"[0].image_id: expected a number, got string"});
  res("[{\"image_id\":1,\"bbox\":[1,2,-3,4],\"score\":1}]", {"[0].bbox", "negative"});
}

TEST(CocoJson, TruncatedRealFilesAreFormatErrors) {
  test::TempDir dir;
  const auto file = dir / "cut.json";
  for (const char* name : {"test_coco.json", "test_coco_det_AP_H_56.json"}) {
    const std::string text = readFileText(cocoData(name));
    for (std::size_t n :
         {std::size_t(0), std::size_t(1), text.size() / 3, text.size() / 2, text.size() - 2}) {
      test::writeText(file, text.substr(0, n));
      EXPECT_THROW(readCocoKeypoints(file), FormatError) << name << " " << n;
      EXPECT_THROW(readCocoResults(file), FormatError) << name << " " << n;
    }
  }
}

TEST(CocoJson, GroundTruthIsNotAResultsFileAndViceVersa) {
  test::expectFormatError([&] { readCocoResults(cocoData("test_coco.json")); },
                          cocoData("test_coco.json"), {"top level", "expected an array"});
  test::expectFormatError([&] { readCocoKeypoints(cocoData("test_coco_det_AP_H_56.json")); },
                          cocoData("test_coco_det_AP_H_56.json"),
                          {"top level", "expected an object"});
}
