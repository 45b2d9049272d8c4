// MOT metrics on hand-counted event sequences (the cases of py-motmetrics' own tests) and
// on the MOTChallenge TUD sequences against py-motmetrics' published figures.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "core/base/error.h"
#include "core/eval/mot_metrics.h"
#include "test_support.h"

namespace s4d::eval {
namespace {

const double kNo = std::numeric_limits<double>::quiet_NaN();

TEST(MotAccumulator, MatchesMissesSwitchesByHand) {
  MotAccumulator acc;
  acc.update({}, std::vector<int>{1, 2}, {});  // all false positives
  acc.update(std::vector<int>{1, 2}, {}, {});  // all misses
  acc.update(std::vector<int>{1, 2}, std::vector<int>{1, 2},
             std::vector<double>{1, 0.5, 0.3, 1});  // o1-h2, o2-h1 (0.8)
  acc.update(std::vector<int>{1, 2}, std::vector<int>{1, 2},
             std::vector<double>{0.2, kNo, kNo, 0.1});  // both switch
  // Cheaper pairs exist, but the previous matches are kept.
  acc.update(std::vector<int>{1, 2}, std::vector<int>{1, 2}, std::vector<double>{5, 1, 1, 5});
  acc.update({}, {}, {});
  const MotMetrics m = acc.metrics();
  EXPECT_EQ(m.frames, 6);
  EXPECT_EQ(m.matches, 4);
  EXPECT_EQ(m.switches, 2);
  EXPECT_EQ(m.falsePositives, 2);
  EXPECT_EQ(m.misses, 2);
  EXPECT_EQ(m.detections(), 6);
  EXPECT_EQ(m.numObjects, 8);
  EXPECT_EQ(m.numPredictions, 8);
  EXPECT_DOUBLE_EQ(m.mota, 1.0 - 6.0 / 8.0);
  EXPECT_NEAR(m.motp, 11.1 / 6.0, 1e-12);
  // Co-occurrences: (1,1) 3, (1,2) 2, (2,1) 2, (2,2) 3 -> identity map 1-1, 2-2: IDTP 6.
  EXPECT_EQ(m.idtp, 6);
  EXPECT_EQ(m.idfn, 2);
  EXPECT_EQ(m.idfp, 2);
  EXPECT_DOUBLE_EQ(m.idf1, 12.0 / 16.0);
  // Both objects tracked on 3 of 4 frames, no miss inside a tracked span.
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_EQ(m.partiallyTracked, 2);
}

TEST(MotAccumulator, AscendAndMigrateAreSwitches) {
  MotAccumulator acc;
  acc.update({}, {}, {});
  acc.update(std::vector<int>{1, 2}, std::vector<int>{1, 2}, std::vector<double>{1, 0, 0, 1});
  acc.update(std::vector<int>{1, 2}, std::vector<int>{1, 2},
             std::vector<double>{0.4, kNo, kNo, 0.4});
  acc.update(std::vector<int>{1, 2}, std::vector<int>{1, 2}, std::vector<double>{0, 1, 1, 0});
  acc.update(std::vector<int>{1, 2}, std::vector<int>{2, 3}, std::vector<double>{1, 0, 0.4, 0.7});
  acc.update(std::vector<int>{1, 3}, std::vector<int>{2, 3}, std::vector<double>{1, 0, 0.4, 0.7});
  acc.update({}, {}, {});
  const MotMetrics m = acc.metrics();
  EXPECT_EQ(m.frames, 7);
  EXPECT_EQ(m.matches, 7);
  EXPECT_EQ(m.switches, 3);
  EXPECT_EQ(m.falsePositives, 0);
  EXPECT_EQ(m.misses, 0);
  EXPECT_NEAR(m.mota, 0.7, 1e-12);
  EXPECT_NEAR(m.motp, 1.6 / 10, 1e-12);
}

TEST(MotAccumulator, FragmentationsAndTrackedRatios) {
  // Object 1 over 10 frames: tracked, miss, miss, tracked x5, miss, tracked -> 2 fragments;
  // tracked 7/10 (partially). Object 2: missed on all 5 frames (mostly lost). Object 3:
  // tracked 5/5 with a miss before (it starts missed: no fragment).
  MotAccumulator acc;
  const bool seen1[10] = {1, 0, 0, 1, 1, 1, 1, 1, 0, 1};
  for (int f = 0; f < 10; ++f) {
    std::vector<int> o{1}, h;
    std::vector<double> d;
    if (f < 5) o.push_back(2);
    if (seen1[f]) h.push_back(7);
    for (std::size_t i = 0; i < o.size(); ++i)
      for (std::size_t j = 0; j < h.size(); ++j) d.push_back(o[i] == 1 ? 0.1 : kNo);
    acc.update(o, h, d);
  }
  for (int f = 0; f < 6; ++f) {
    acc.update(std::vector<int>{3}, f == 0 ? std::vector<int>{} : std::vector<int>{9},
               f == 0 ? std::vector<double>{} : std::vector<double>{0.25});
  }
  const MotMetrics m = acc.metrics();
  EXPECT_EQ(m.fragmentations, 2);
  EXPECT_EQ(m.partiallyTracked, 1);
  EXPECT_EQ(m.mostlyLost, 1);
  EXPECT_EQ(m.mostlyTracked, 1);
  EXPECT_EQ(m.numUniqueObjects, 3);
  EXPECT_EQ(m.misses, 3 + 5 + 1);
  EXPECT_EQ(m.switches, 0);
}

TEST(MotAccumulator, EmptyAndBadInput) {
  MotAccumulator empty;
  const MotMetrics e = empty.metrics();
  EXPECT_TRUE(std::isnan(e.mota));
  EXPECT_TRUE(std::isnan(e.motp));
  EXPECT_EQ(e.frames, 0);
  MotAccumulator acc;
  EXPECT_THROW(acc.update(std::vector<int>{1, 2}, std::vector<int>{1}, std::vector<double>{1}),
               InvalidArgument);
  EXPECT_THROW(acc.update(std::vector<int>{1, 1}, {}, {}), InvalidArgument);
  MotEvalOptions o;
  o.iouThreshold = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
}

TEST(MotEval, BoxesByHand) {
  // One person, three frames: exact, IoU 1/3 (below 0.5: miss + FP), exact with another ID.
  auto d = [](int frame, int id, double x) {
    Detection r;
    r.frame = frame;
    r.trackId = id;
    r.box = {x, 0, x + 10, 10};
    return r;
  };
  const std::vector<Detection> gt = {d(0, 1, 0), d(1, 1, 0), d(2, 1, 0)};
  const std::vector<Detection> test = {d(0, 5, 0), d(1, 5, 5), d(2, 6, 0)};
  const MotMetrics m = evaluateMot(gt, test);
  EXPECT_EQ(m.matches, 1);
  EXPECT_EQ(m.switches, 1);
  EXPECT_EQ(m.misses, 1);
  EXPECT_EQ(m.falsePositives, 1);
  EXPECT_EQ(m.fragmentations, 1);
  EXPECT_NEAR(m.mota, 1.0 - 3.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.motp, 0.0, 1e-12);
  // The IoU threshold 0.3 lets the middle frame match (distance 2/3).
  MotEvalOptions loose;
  loose.iouThreshold = 0.3;
  const MotMetrics l = evaluateMot(gt, test, loose);
  EXPECT_EQ(l.matches, 2);
  EXPECT_EQ(l.switches, 1);
  EXPECT_NEAR(l.motp, (2.0 / 3.0) / 3.0, 1e-12);
  EXPECT_EQ(l.idtp, 2);
}

struct TudExpected {
  const char* name;
  double idf1, idp, idr, recall, precision;
  int unique, mt, pt, ml, fp, fn, idsw, frag;
  double mota, motp;
};

TEST(MotEval, TudSequencesMatchPyMotmetrics) {
  // py-motmetrics' test_motchallenge_files (iou, distth 0.5).
  const TudExpected cases[] = {
      {"TUD-Campus", 0.557659, 0.729730, 0.451253, 0.582173, 0.941441, 8, 1, 6, 1, 13, 150, 7, 7,
       0.526462, 0.277201},
      {"TUD-Stadtmitte", 0.644619, 0.819760, 0.531142, 0.608997, 0.939920, 10, 5, 4, 1, 45, 452, 7,
       6, 0.564014, 0.345904},
  };
  for (const TudExpected& e : cases) {
    SCOPED_TRACE(e.name);
    const auto dir = test::sharedTestData() / "mot" / e.name;
    const MotMetrics m = evaluateMotFiles(dir / "gt.txt", dir / "test.txt");
    EXPECT_NEAR(m.idf1, e.idf1, 1e-5);
    EXPECT_NEAR(m.idp, e.idp, 1e-5);
    EXPECT_NEAR(m.idr, e.idr, 1e-5);
    EXPECT_NEAR(m.recall, e.recall, 1e-5);
    EXPECT_NEAR(m.precision, e.precision, 1e-5);
    EXPECT_EQ(m.numUniqueObjects, e.unique);
    EXPECT_EQ(m.mostlyTracked, e.mt);
    EXPECT_EQ(m.partiallyTracked, e.pt);
    EXPECT_EQ(m.mostlyLost, e.ml);
    EXPECT_EQ(m.falsePositives, e.fp);
    EXPECT_EQ(m.misses, e.fn);
    EXPECT_EQ(m.switches, e.idsw);
    EXPECT_EQ(m.fragmentations, e.frag);
    EXPECT_NEAR(m.mota, e.mota, 1e-5);
    EXPECT_NEAR(m.motp, e.motp, 1e-5);
  }
}

TEST(MotEval, BadFilesNameTheFile) {
  test::TempDir dir("mot");
  const auto gt = test::sharedTestData() / "mot" / "TUD-Campus" / "gt.txt";
  {
    std::ofstream f(dir / "dup.txt");
    f << "1,3,10,10,20,40,1,-1,-1,-1\n1,3,50,10,20,40,1,-1,-1,-1\n";
  }
  try {
    evaluateMotFiles(gt, dir / "dup.txt");
    FAIL() << "duplicate id accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.txt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos);
  }
  {
    std::ofstream f(dir / "cut.txt");
    f << "1,3,10,10,20,40,1,-1,-1,-1\n2,3,10,1";
  }
  {
    std::ofstream f(dir / "nan.txt");
    f << "1,3,nan,10,20,40,1,-1,-1,-1\n";
  }
  EXPECT_THROW(evaluateMotFiles(gt, dir / "cut.txt"), FormatError);
  EXPECT_THROW(evaluateMotFiles(dir / "nan.txt", gt), FormatError);
  EXPECT_THROW(evaluateMotFiles(dir / "missing.txt", gt), FormatError);
}

}  // namespace
}  // namespace s4d::eval
