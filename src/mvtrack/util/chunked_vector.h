#pragma once
// A growable sequence stored in fixed-size chunks: appending never moves or copies what is
// already stored, so a sequence that grows to megabytes touches each page once. (A
// std::vector doubling its way up copies everything about once more and, above malloc's mmap
// threshold, faults in fresh pages at every doubling; for the tracker's per-frame steps that
// cost more than the filtering.) Indexing is one division by a power of two.

#include <cstddef>
#include <utility>
#include <vector>

#include "mvtrack/util/error.h"

namespace mvtrack {

template <typename T, size_t kChunkSize = 1024>
class ChunkedVector {
  static_assert(kChunkSize > 0 && (kChunkSize & (kChunkSize - 1)) == 0, "chunk size must be a power of two");

 public:
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  T& operator[](size_t i) { return chunks_[i / kChunkSize][i % kChunkSize]; }
  const T& operator[](size_t i) const { return chunks_[i / kChunkSize][i % kChunkSize]; }
  T& back() {
    MVTRACK_CHECK(size_ > 0);
    return (*this)[size_ - 1];
  }
  const T& back() const {
    MVTRACK_CHECK(size_ > 0);
    return (*this)[size_ - 1];
  }

  void push_back(T value) {
    if (size_ == chunks_.size() * kChunkSize) {
      chunks_.emplace_back();
      chunks_.back().reserve(kChunkSize);
    }
    chunks_[size_ / kChunkSize].push_back(std::move(value));
    ++size_;
  }

  void pop_back() {
    MVTRACK_CHECK(size_ > 0);
    --size_;
    chunks_[size_ / kChunkSize].pop_back();
    if (chunks_.back().empty()) chunks_.pop_back();
  }

  // Frees every chunk.
  void clear() {
    std::vector<std::vector<T>>().swap(chunks_);
    size_ = 0;
  }

 private:
  std::vector<std::vector<T>> chunks_;
  size_t size_ = 0;
};

}  // namespace mvtrack
