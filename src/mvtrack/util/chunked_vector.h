#pragma once
// A growable sequence stored in fixed-size chunks: appending never moves or copies what is
// already stored, so a sequence that grows to megabytes touches each page once. (A
// std::vector doubling its way up copies everything about once more and, above malloc's mmap
// threshold, faults in fresh pages at every doubling; for the tracker's per-frame steps that
// cost more than the filtering.) Indexing is one division by a power of two.
//
// Copies share their chunks until one of them writes to a chunk (copy on write): a copy costs
// one pointer per chunk, and the first write to a shared chunk copies that chunk alone. The
// tracker's hypotheses (tracking.hypotheses.count) copy whole trackers every frame; their histories
// differ only in their last steps, so they use small chunks (SetChunkSize); the tracker alone
// the default, whose large chunks are faster to fill. Not for sharing between threads.

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "mvtrack/util/error.h"

namespace mvtrack {

template <typename T, size_t kDefaultChunkSize = 1024>
class ChunkedVector {
  static_assert(kDefaultChunkSize > 0 && (kDefaultChunkSize & (kDefaultChunkSize - 1)) == 0,
                "chunk size must be a power of two");

 public:
  // Elements per chunk from now on: a power of two; only while empty (a bug otherwise).
  void SetChunkSize(size_t chunk_size) {
    MVTRACK_CHECK(empty() && chunk_size > 0 && (chunk_size & (chunk_size - 1)) == 0);
    chunk_size_ = chunk_size;
    shift_ = 0;
    while ((size_t{1} << shift_) < chunk_size) ++shift_;
  }
  size_t chunk_size() const { return chunk_size_; }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  T& operator[](size_t i) { return Own(i >> shift_)[i & (chunk_size_ - 1)]; }
  const T& operator[](size_t i) const { return (*chunks_[i >> shift_])[i & (chunk_size_ - 1)]; }
  T& back() {
    MVTRACK_CHECK(size_ > 0);
    return (*this)[size_ - 1];
  }
  const T& back() const {
    MVTRACK_CHECK(size_ > 0);
    return (*this)[size_ - 1];
  }

  void push_back(T value) {
    if (size_ == chunks_.size() * chunk_size_) {
      chunks_.push_back(std::make_shared<std::vector<T>>());
      chunks_.back()->reserve(chunk_size_);
    }
    Own(size_ >> shift_).push_back(std::move(value));
    ++size_;
  }

  void pop_back() {
    MVTRACK_CHECK(size_ > 0);
    --size_;
    Own(size_ >> shift_).pop_back();
    if (chunks_.back()->empty()) chunks_.pop_back();
  }

  // Frees every chunk (that no copy shares).
  void clear() {
    std::vector<std::shared_ptr<std::vector<T>>>().swap(chunks_);
    size_ = 0;
  }

  // Whether chunk c is stored once (for the tests of copy on write).
  bool OwnsChunk(size_t c) const { return chunks_[c].use_count() == 1; }

 private:
  // Chunk c, copied first when another ChunkedVector shares it.
  std::vector<T>& Own(size_t c) {
    std::shared_ptr<std::vector<T>>& chunk = chunks_[c];
    if (chunk.use_count() > 1) {
      auto copy = std::make_shared<std::vector<T>>();
      copy->reserve(chunk_size_);
      copy->assign(chunk->begin(), chunk->end());
      chunk = std::move(copy);
    }
    return *chunk;
  }

  static constexpr size_t DefaultShift() {
    size_t shift = 0;
    while ((size_t{1} << shift) < kDefaultChunkSize) ++shift;
    return shift;
  }

  std::vector<std::shared_ptr<std::vector<T>>> chunks_;
  size_t size_ = 0;
  size_t chunk_size_ = kDefaultChunkSize;
  size_t shift_ = DefaultShift();
};

}  // namespace mvtrack
