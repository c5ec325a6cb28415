#pragma once
// Test helper (header only): damages chosen frames of an mp4 as OpenCV's VideoWriter writes
// it, to test the readers of broken videos (detection, the viewer's frame source).

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "mvtrack/util/file_util.h"

namespace mvtrack::test {

inline uint32_t Be32(const std::string& b, size_t at) {
  return (uint32_t{static_cast<uint8_t>(b[at])} << 24) | (uint32_t{static_cast<uint8_t>(b[at + 1])} << 16) |
         (uint32_t{static_cast<uint8_t>(b[at + 2])} << 8) | uint32_t{static_cast<uint8_t>(b[at + 3])};
}

// Offset of the payload of box `type` (4 letters) inside [begin, end), or npos.
inline size_t FindBox(const std::string& b, size_t begin, size_t end, const std::string& type, size_t* box_end) {
  for (size_t p = begin; p + 8 <= end;) {
    const size_t size = Be32(b, p);
    if (size < 8 || p + size > end) return std::string::npos;
    if (b.compare(p + 4, 4, type) == 0) {
      *box_end = p + size;
      return p + 8;
    }
    p += size;
  }
  return std::string::npos;
}

// Overwrites the listed video samples (frames) of an mp4 with zeros: moov/trak/mdia/minf/stbl,
// sizes from stsz, one chunk offset per sample run from stco and stsc (as OpenCV writes them).
inline void CorruptMp4Samples(const std::filesystem::path& path, const std::vector<int>& frames) {
  std::string b = ReadFileToString(path);
  size_t begin = 0, end = b.size();
  for (const char* type : {"moov", "trak", "mdia", "minf", "stbl"}) {
    begin = FindBox(b, begin, end, type, &end);
    ASSERT_NE(begin, std::string::npos) << type;
  }
  size_t e = 0;
  const size_t stsz = FindBox(b, begin, end, "stsz", &e), stco = FindBox(b, begin, end, "stco", &e),
               stsc = FindBox(b, begin, end, "stsc", &e);
  ASSERT_NE(stsz, std::string::npos);
  ASSERT_NE(stco, std::string::npos);
  ASSERT_NE(stsc, std::string::npos);
  const uint32_t fixed_size = Be32(b, stsz + 4), samples = Be32(b, stsz + 8);
  std::vector<std::pair<uint32_t, uint32_t>> offsets;  // per sample: offset, size
  const uint32_t chunks = Be32(b, stco + 4), entries = Be32(b, stsc + 4);
  uint32_t k = 0;
  for (uint32_t c = 0; c < chunks; ++c) {
    uint32_t per_chunk = 0;
    for (uint32_t i = 0; i < entries; ++i)
      if (Be32(b, stsc + 8 + 12 * i) <= c + 1) per_chunk = Be32(b, stsc + 12 + 12 * i);
    uint32_t offset = Be32(b, stco + 8 + 4 * c);
    for (uint32_t i = 0; i < per_chunk && k < samples; ++i, ++k) {
      const uint32_t size = fixed_size ? fixed_size : Be32(b, stsz + 12 + 4 * k);
      offsets.emplace_back(offset, size);
      offset += size;
    }
  }
  ASSERT_EQ(offsets.size(), samples);
  for (const int f : frames) {
    ASSERT_LT(static_cast<size_t>(f), offsets.size());
    std::fill_n(b.begin() + offsets[f].first, offsets[f].second, '\0');
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
}

}  // namespace mvtrack::test
