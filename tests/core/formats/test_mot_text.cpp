#include <gtest/gtest.h>

#include <set>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/formats/mot_text.h"
#include "format_test_util.h"
#include "test_support.h"

using namespace s4d;

namespace {

std::filesystem::path motData(const std::string& rel) {
  return test::sharedTestData() / "mot" / rel;
}

struct Summary {
  std::size_t rows = 0;
  int firstFrame = 1 << 30, lastFrame = -1;
  std::size_t ids = 0, rowsInFrame0 = 0;
};

Summary summarize(const std::vector<Detection>& d) {
  Summary s;
  std::set<int> ids;
  s.rows = d.size();
  for (const Detection& x : d) {
    s.firstFrame = std::min(s.firstFrame, x.frame);
    s.lastFrame = std::max(s.lastFrame, x.frame);
    ids.insert(x.trackId);
    s.rowsInFrame0 += x.frame == 0 ? 1 : 0;
  }
  s.ids = ids.size();
  return s;
}

}  // namespace

// Counts from numpy.loadtxt of the same files (rows, frame range, distinct ids).
TEST(MotText, ReadsRealGroundTruthAndTrackerFiles) {
  struct Expected {
    const char* file;
    std::size_t rows;
    int lastFrame1Based;
    std::size_t ids, frame1Rows;
  };
  const Expected all[] = {{"TUD-Campus/gt.txt", 359, 71, 8, 6},
                          {"TUD-Campus/test.txt", 222, 71, 13, 4},
                          {"TUD-Stadtmitte/gt.txt", 1156, 179, 10, 7},
                          {"TUD-Stadtmitte/test.txt", 749, 179, 12, 5}};
  for (const Expected& e : all) {
    const Summary s = summarize(readMot(motData(e.file)));
    EXPECT_EQ(s.rows, e.rows) << e.file;
    EXPECT_EQ(s.firstFrame, 0) << e.file;  // 1-based "1" is frame 0
    EXPECT_EQ(s.lastFrame, e.lastFrame1Based - 1) << e.file;
    EXPECT_EQ(s.ids, e.ids) << e.file;
    EXPECT_EQ(s.rowsInFrame0, e.frame1Rows) << e.file;
  }
}

TEST(MotText, ConvertsBoxesAndKeepsExtraColumns) {
  // First line "1,3,113.84,274.5,57.307,130.05,-1,-1,-1,-1"
  const auto test = readMotRecords(motData("TUD-Campus/test.txt"));
  const Detection& d = test[0].detection;
  EXPECT_EQ(d.frame, 0);
  EXPECT_EQ(d.trackId, 3);
  EXPECT_DOUBLE_EQ(d.box.x1, 113.84);
  EXPECT_DOUBLE_EQ(d.box.y1, 274.5);
  EXPECT_DOUBLE_EQ(d.box.x2, 113.84 + 57.307);
  EXPECT_DOUBLE_EQ(d.box.y2, 274.5 + 130.05);
  EXPECT_DOUBLE_EQ(d.score, -1.0);
  // Stadtmitte gt line 1 "1,1,88,99,61.08,218.56,1,4.4852,5.5016,0" has world coordinates.
  const auto gt = readMotRecords(motData("TUD-Stadtmitte/gt.txt"));
  EXPECT_EQ(gt[0].columnCount, 10);
  EXPECT_DOUBLE_EQ(gt[0].extra[0], 4.4852);
  EXPECT_DOUBLE_EQ(gt[0].extra[1], 5.5016);
  EXPECT_DOUBLE_EQ(gt[0].extra[2], 0.0);
  EXPECT_DOUBLE_EQ(gt[0].detection.score, 1.0);
}

TEST(MotText, RewritingRealFilesReproducesTheirBytes) {
  test::TempDir dir;
  MotWriteOptions crlf;
  crlf.crlf = true;  // the MOT15 files have Windows line ends
  for (const char* name : {"TUD-Campus/gt.txt", "TUD-Campus/test.txt", "TUD-Stadtmitte/gt.txt",
                           "TUD-Stadtmitte/test.txt"}) {
    const auto out = dir / "out.txt";
    writeMotRecords(out, readMotRecords(motData(name)), crlf);
    EXPECT_EQ(readFileText(out), readFileText(motData(name))) << name;
  }
}

TEST(MotText, DetectionRoundTripAndShortColumnCounts) {
  test::TempDir dir;
  const auto file = dir / "mot.txt";
  test::writeText(file,
                  "1,1,10,20,30,40\n"                   // 6 columns: conf defaults to 1
                  "2, 2, 1.5, 2.5, 3.25, 4.125, 0.9\n"  // spaces after commas
                  "3 -1 0 0 5 5 0.5 -1 -1\n"            // whitespace-separated, 9 columns
                  "4,7,1,1,1,1,1,1,0.25\n");            // MOT16 gt: class 1, visibility 0.25
  const auto records = readMotRecords(file);
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0].columnCount, 6);
  EXPECT_DOUBLE_EQ(records[0].detection.score, 1.0);
  EXPECT_DOUBLE_EQ(records[1].detection.box.x2, 4.75);
  EXPECT_EQ(records[2].detection.trackId, -1);
  EXPECT_EQ(records[2].detection.frame, 2);
  EXPECT_DOUBLE_EQ(records[3].extra[1], 0.25);
  const auto out = dir / "out.txt";
  writeMotRecords(out, records);
  EXPECT_EQ(readFileText(out),
            "1,1,10,20,30,40\n2,2,1.5,2.5,3.25,4.125,0.9\n3,-1,0,0,5,5,0.5,-1,-1\n"
            "4,7,1,1,1,1,1,1,0.25\n");

  std::vector<Detection> dets(2);
  dets[0].frame = 0;
  dets[0].trackId = 5;
  dets[0].box = {100.125, 50, 150.375, 200};
  dets[0].score = 0.75;
  dets[1].frame = 9;
  writeMot(out, dets);
  EXPECT_EQ(readFileText(out),
            "1,5,100.125,50,50.25,150,0.75,-1,-1,-1\n10,-1,0,0,0,0,1,-1,-1,-1\n");
  const auto back = readMot(out);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].frame, 9);
  EXPECT_DOUBLE_EQ(back[0].box.x2, 150.375);
  dets[0].frame = -1;
  EXPECT_THROW(writeMot(out, dets), InvalidArgument);
}

TEST(MotText, BadLinesNameFileLineAndProblem) {
  test::TempDir dir;
  const auto file = dir / "bad.txt";
  auto check = [&](const std::string& text, std::initializer_list<std::string> parts) {
    test::writeText(file, text);
    test::expectFormatError([&] { readMot(file); }, file, parts);
  };
  check("1,1,1,1,1,1,1,-1,-1,-1\n1,2,1,1,1\n", {"line 2", "6 to 10", "found 5"});
  check("1,1,1,1,1,1,1,-1,-1,-1,7\n", {"line 1", "found 11"});
  check("1,1,1,1,1,1,1\n\n0,1,1,1,1,1,1\n", {"line 3", "1-based"});
  check("1,1.5,1,1,1,1,1\n", {"line 1", "id (column 2)", "integer"});
  check("1,1,abc,1,1,1,1\n", {"line 1", "bb_left (column 3)", "'abc'"});
  check("1,1,1,1,nan,1,1\n", {"line 1", "bb_width (column 5)", "not finite"});
  check("1,1,1,1,,1,1\n", {"line 1", "bb_width (column 5)", "empty"});
  check("1,1,1,1,-3,1,1\n", {"line 1", "negative"});
}
