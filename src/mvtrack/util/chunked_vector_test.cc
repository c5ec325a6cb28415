#include "mvtrack/util/chunked_vector.h"

#include <string>

#include <gtest/gtest.h>

namespace mvtrack {
namespace {

TEST(ChunkedVector, KeepsOrderAcrossChunksAndNeverMovesStoredElements) {
  ChunkedVector<std::string, 4> v;
  EXPECT_TRUE(v.empty());
  std::vector<const std::string*> addresses;
  for (int i = 0; i < 11; ++i) {
    v.push_back(std::to_string(i));
    addresses.push_back(&v.back());
  }
  ASSERT_EQ(v.size(), 11u);
  for (int i = 0; i < 11; ++i) {
    EXPECT_EQ(v[i], std::to_string(i));
    EXPECT_EQ(&v[i], addresses[i]) << i;  // appending did not relocate element i
  }
  v[5] = "five";
  EXPECT_EQ(v[5], "five");
}

TEST(ChunkedVector, PopBackAcrossAChunkBoundaryThenGrowsAgain) {
  ChunkedVector<int, 2> v;
  for (int i = 0; i < 5; ++i) v.push_back(i);
  v.pop_back();
  v.pop_back();
  v.pop_back();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v.back(), 1);
  v.push_back(7);
  v.push_back(8);
  EXPECT_EQ(v.size(), 4u);
  EXPECT_EQ(v[2], 7);
  EXPECT_EQ(v[3], 8);
  v.clear();
  EXPECT_TRUE(v.empty());
  v.push_back(3);
  EXPECT_EQ(v[0], 3);
}

TEST(ChunkedVector, BackOfEmptyIsABug) {
  ChunkedVector<int, 2> v;
  EXPECT_THROW(v.back(), InternalError);
}

}  // namespace
}  // namespace mvtrack
