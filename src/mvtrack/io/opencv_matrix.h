#pragma once
// The numbers of an OpenCV FileStorage matrix node (internal to the io module), read from the
// tree of opencv_storage.h with OpenCV's rules and our bounds.

#include <vector>

#include "mvtrack/io/opencv_storage.h"

namespace mvtrack {

struct StorageMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> values;  // row-major, rows * cols, all finite
};

// The numbers of a matrix node: an opencv-matrix map (rows, cols, dt, data; single channel,
// at most 64 numbers, data holding rows x cols of them, converted to dt's type as OpenCV
// does), a list of numbers (1 x n) or a list of equally long lists (n x m). Throws
// ParseError(source, line, "<key>: ...") otherwise, and for a number that is not finite.
StorageMatrix ReadStorageMatrix(const StorageNode& node, const std::string& source, const std::string& key);

}  // namespace mvtrack
