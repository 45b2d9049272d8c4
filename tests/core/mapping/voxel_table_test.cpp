// Voxel keys, the hash table and the ray walk against hand-computed answers.

#include <gtest/gtest.h>

#include <vector>

#include "core/mapping/voxel_table.h"

namespace s4d::mapping {
namespace {

TEST(VoxelTable, PackUnpackRoundTripsAndRefusesOutOfRange) {
  for (const auto& v :
       {Eigen::Matrix<std::int64_t, 3, 1>(0, 0, 0), Eigen::Matrix<std::int64_t, 3, 1>(-5, 17, -1),
        Eigen::Matrix<std::int64_t, 3, 1>(kVoxelAxisHalfRange - 1, -kVoxelAxisHalfRange, 3)}) {
    const auto key = packVoxel(v[0], v[1], v[2]);
    ASSERT_NE(key, kNoVoxel);
    EXPECT_EQ(unpackVoxel(key), v);
  }
  EXPECT_EQ(packVoxel(kVoxelAxisHalfRange, 0, 0), kNoVoxel);
}

TEST(VoxelTable, InsertsFindsAndGrows) {
  VoxelTable<int> t("t", 1'000'000);
  for (int i = 0; i < 5000; ++i) t.insert(packVoxel(i, -i, i % 7)) = i;
  EXPECT_EQ(t.size(), 5000u);
  for (int i = 0; i < 5000; ++i) ASSERT_EQ(*t.find(packVoxel(i, -i, i % 7)), i);
  EXPECT_EQ(t.find(packVoxel(1, 1, 1)), nullptr);
  VoxelTable<int> small("small", 10);
  for (int i = 0; i < 10; ++i) small.insert(packVoxel(i, 0, 0));
  EXPECT_THROW(small.insert(packVoxel(99, 0, 0)), Error);
}

TEST(TraverseVoxels, WalksTheCellsASegmentCrosses) {
  std::vector<std::array<std::int64_t, 3>> cells;
  const auto collect = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    cells.push_back({x, y, z});
    return true;
  };
  // Along +x from the middle of cell 0 to the middle of cell 3: cells 0..3.
  traverseVoxels({0.5, 0.5, 0.5}, {3.5, 0.5, 0.5}, 1.0, collect);
  ASSERT_EQ(cells.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(cells[i], (std::array<std::int64_t, 3>{i, 0, 0}));
  // A diagonal in the xy plane, voxel 0.5: from (0.1, 0.1) to (0.9, 0.6) crosses
  // (0,0) -> (1,0) at x = 0.5 (y = 0.35) -> (1,1) at y = 0.5.
  cells.clear();
  traverseVoxels({0.1, 0.1, 0.2}, {0.9, 0.6, 0.2}, 2.0, collect);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[1], (std::array<std::int64_t, 3>{1, 0, 0}));
  EXPECT_EQ(cells[2], (std::array<std::int64_t, 3>{1, 1, 0}));
  // Negative direction: from 2.5 down to -1.5 visits 2, 1, 0, -1, -2.
  cells.clear();
  traverseVoxels({0.5, 0.5, 2.5}, {0.5, 0.5, -1.5}, 1.0, collect);
  ASSERT_EQ(cells.size(), 5u);
  EXPECT_EQ(cells.back(), (std::array<std::int64_t, 3>{0, 0, -2}));
}

}  // namespace
}  // namespace s4d::mapping
