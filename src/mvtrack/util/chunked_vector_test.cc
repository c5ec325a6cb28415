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

TEST(ChunkedVector, CopiesShareChunksUntilOneWrites) {
  ChunkedVector<int, 4> a;
  for (int i = 0; i < 10; ++i) a.push_back(i);
  ChunkedVector<int, 4> b = a;
  EXPECT_FALSE(a.OwnsChunk(0));
  EXPECT_FALSE(b.OwnsChunk(2));
  // Writing to the copy's last chunk copies that chunk alone; the original is unchanged.
  b.back() = 90;
  b.push_back(10);
  EXPECT_TRUE(b.OwnsChunk(2));
  EXPECT_FALSE(b.OwnsChunk(0));
  EXPECT_EQ(a.size(), 10u);
  EXPECT_EQ(a.back(), 9);
  EXPECT_EQ(b[9], 90);
  EXPECT_EQ(b[10], 10);
  // A write through the original's index operator copies its shared chunk too.
  a[1] = 11;
  EXPECT_EQ(b[1], 1);
  EXPECT_EQ(a[1], 11);
  EXPECT_TRUE(a.OwnsChunk(0) && b.OwnsChunk(0));
  // pop_back on a shared chunk leaves the other copy whole.
  ChunkedVector<int, 4> c = b;
  c.pop_back();
  c.pop_back();
  c.pop_back();
  EXPECT_EQ(c.size(), 8u);
  EXPECT_EQ(b.size(), 11u);
  EXPECT_EQ(b[8], 8);
}

TEST(ChunkedVector, ChunkSizeIsSetWhileEmpty) {
  ChunkedVector<int, 4> v;
  EXPECT_EQ(v.chunk_size(), 4u);
  v.SetChunkSize(2);
  for (int i = 0; i < 5; ++i) v.push_back(i);
  EXPECT_EQ(v[4], 4);
  ChunkedVector<int, 4> copy = v;
  copy.push_back(5);  // the third chunk of two is v's too until now
  EXPECT_TRUE(copy.OwnsChunk(2));
  EXPECT_FALSE(copy.OwnsChunk(1));
  EXPECT_THROW(v.SetChunkSize(8), InternalError);
  ChunkedVector<int, 4> w;
  EXPECT_THROW(w.SetChunkSize(3), InternalError);
}

TEST(ChunkedVector, BackOfEmptyIsABug) {
  ChunkedVector<int, 2> v;
  EXPECT_THROW(v.back(), InternalError);
}

}  // namespace
}  // namespace mvtrack
