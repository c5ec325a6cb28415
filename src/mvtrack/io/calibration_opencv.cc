// OpenCV FileStorage calibrations (XML, YAML, JSON) through cv::FileStorage itself, so any
// file OpenCV writes is read and every file written here loads in OpenCV.

#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "mvtrack/io/calibration_import.h"
#include "mvtrack/io/calibration_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// The numbers of a matrix node: an !!opencv-matrix map, or a (nested) list of numbers.
// Returns rows x cols in `rows`, `cols` (a list is 1 x n; a list of lists is n x m).
std::vector<double> ReadNumbers(const cv::FileNode& node, const std::string& source, const std::string& key,
                                int* rows, int* cols) {
  std::vector<double> values;
  if (node.isMap()) {
    // OpenCV allocates rows x cols before it reads `data`: a corrupt size would ask for
    // gigabytes. A calibration matrix has at most a few dozen numbers.
    constexpr int kMaxElements = 64;
    const cv::FileNode rows_node = node["rows"], cols_node = node["cols"], data_node = node["data"];
    if (!rows_node.isInt() || !cols_node.isInt() || !data_node.isSeq())
      throw ParseError(source, 0, fmt::format("{}: expected an opencv-matrix (rows, cols, dt, data)", key));
    const int declared_rows = static_cast<int>(rows_node), declared_cols = static_cast<int>(cols_node);
    if (declared_rows < 1 || declared_cols < 1 || declared_rows > kMaxElements || declared_cols > kMaxElements ||
        declared_rows * declared_cols > kMaxElements ||
        static_cast<size_t>(declared_rows * declared_cols) != data_node.size())
      throw ParseError(source, 0,
                       fmt::format("{}: rows {} x cols {} does not match {} data values (at most {} expected)", key,
                                   declared_rows, declared_cols, data_node.size(), kMaxElements));
    cv::Mat m;
    try {
      node >> m;
    } catch (const cv::Exception& e) {
      throw ParseError(source, 0, fmt::format("{}: expected an opencv-matrix (rows, cols, dt, data): {}", key, e.msg));
    }
    if (m.empty()) throw ParseError(source, 0, fmt::format("{}: expected an opencv-matrix (rows, cols, dt, data)", key));
    if (m.channels() != 1) throw ParseError(source, 0, fmt::format("{}: expected a single-channel matrix", key));
    cv::Mat d;
    m.convertTo(d, CV_64F);
    *rows = d.rows;
    *cols = d.cols;
    for (int r = 0; r < d.rows; ++r)
      for (int c = 0; c < d.cols; ++c) values.push_back(d.at<double>(r, c));
  } else if (node.isSeq()) {
    *rows = 0;
    *cols = 0;
    for (const cv::FileNode& item : node) {
      if (item.isSeq()) {
        int sub_cols = 0;
        for (const cv::FileNode& x : item) {
          if (!x.isReal() && !x.isInt()) throw ParseError(source, 0, fmt::format("{}: expected numbers", key));
          values.push_back(static_cast<double>(x));
          ++sub_cols;
        }
        if (*rows > 0 && sub_cols != *cols) throw ParseError(source, 0, fmt::format("{}: rows of unequal length", key));
        *cols = sub_cols;
        ++*rows;
      } else if (item.isReal() || item.isInt()) {
        values.push_back(static_cast<double>(item));
        *rows = 1;
        ++*cols;
      } else {
        throw ParseError(source, 0, fmt::format("{}: expected numbers", key));
      }
    }
  } else {
    throw ParseError(source, 0, fmt::format("{}: expected a matrix", key));
  }
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw ParseError(source, 0, fmt::format("{}: element {}: expected a finite number, got {}", key, i, values[i]));
  return values;
}

std::vector<double> ReadVectorKey(const cv::FileNode& parent, const char* key, const std::string& context,
                                  const std::string& source, std::initializer_list<int> allowed_sizes) {
  const cv::FileNode node = parent[key];
  const std::string name = context + key;
  if (node.empty()) throw ParseError(source, 0, fmt::format("{}: missing key", name));
  int rows = 0, cols = 0;
  std::vector<double> values = ReadNumbers(node, source, name, &rows, &cols);
  bool ok = rows == 1 || cols == 1;
  bool size_ok = false;
  for (int n : allowed_sizes) size_ok = size_ok || static_cast<int>(values.size()) == n;
  if (!ok || !size_ok) {
    std::string sizes;
    for (int n : allowed_sizes) sizes += (sizes.empty() ? "" : " or ") + std::to_string(n);
    throw ParseError(source, 0, fmt::format("{}: expected a vector of {} numbers, got a {}x{} matrix", name, sizes,
                                            rows, cols));
  }
  return values;
}

int ReadOptionalInt(const cv::FileNode& parent, const char* key, const std::string& context, const std::string& source,
                    bool* present) {
  const cv::FileNode node = parent[key];
  *present = !node.empty();
  if (!*present) return 0;
  if (!node.isInt()) throw ParseError(source, 0, fmt::format("{}{}: expected an integer", context, key));
  return static_cast<int>(node);
}

ImportedCamera ReadCamera(const cv::FileNode& node, const std::string& context, const std::string& source,
                          const std::string& default_name, double metres_per_unit) {
  ImportedCamera camera;
  const cv::FileNode name = node["camera_name"];
  if (!name.empty() && !name.isString())
    throw ParseError(source, 0, fmt::format("{}camera_name: expected a string", context));
  camera.name = name.empty() ? default_name : static_cast<std::string>(name);
  const std::string ctx = context.empty() ? std::string() : context;
  const cv::FileNode k_node = node["camera_matrix"];
  if (k_node.empty()) throw ParseError(source, 0, fmt::format("{}camera_matrix: missing key", ctx));
  int rows = 0, cols = 0;
  const std::vector<double> k_values = ReadNumbers(k_node, source, ctx + "camera_matrix", &rows, &cols);
  if (rows != 3 || cols != 3)
    throw ParseError(source, 0, fmt::format("{}camera_matrix: expected a 3x3 matrix, got {}x{}", ctx, rows, cols));
  const Eigen::Matrix3d k = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k_values.data());
  const std::vector<double> dist = ReadVectorKey(node, "distortion_coefficients", ctx, source, {4, 5, 8, 12, 14});
  const std::vector<double> rvec = ReadVectorKey(node, "rvec", ctx, source, {3});
  const std::vector<double> tvec = ReadVectorKey(node, "tvec", ctx, source, {3});
  bool has_width = false, has_height = false;
  const int width = ReadOptionalInt(node, "image_width", ctx, source, &has_width);
  const int height = ReadOptionalInt(node, "image_height", ctx, source, &has_height);
  if (has_width != has_height)
    throw ParseError(source, 0, fmt::format("{}image_width and image_height: expected both or neither", ctx));
  camera.image_size_known = has_width;
  camera.intrinsics = IntrinsicsFromMatrix(k, dist, width, height, has_width, source, 0,
                                           ctx.empty() ? camera.name : ctx.substr(0, ctx.size() - 2));
  camera.world_from_cam = WorldFromCamFromRvecTvec(Eigen::Vector3d(rvec[0], rvec[1], rvec[2]),
                                                   Eigen::Vector3d(tvec[0], tvec[1], tvec[2]), metres_per_unit);
  return camera;
}

// Runs `read` on the root of an OpenCV FileStorage text; OpenCV's own errors become ParseErrors.
template <typename Read>
auto WithFileStorageRoot(const std::string& text, const std::string& source, const Read& read) {
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) throw ParseError(source, 0, "not an OpenCV FileStorage file (XML, YAML or JSON)");
    return read(fs.root());
  } catch (const cv::Exception& e) {
    throw ParseError(source, 0, fmt::format("not a valid OpenCV FileStorage file: {}", e.msg));
  }
}

cv::Mat ColumnMat(const std::vector<double>& values) {
  cv::Mat m(static_cast<int>(values.size()), 1, CV_64F);
  for (size_t i = 0; i < values.size(); ++i) m.at<double>(static_cast<int>(i), 0) = values[i];
  return m;
}

void WriteCamera(cv::FileStorage& fs, const ImportedCamera& c, double metres_per_unit) {
  const Intrinsics& in = c.intrinsics;
  fs << "camera_name" << c.name;
  if (c.image_size_known) fs << "image_width" << in.width_px << "image_height" << in.height_px;
  cv::Mat k = (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  fs << "camera_matrix" << k;
  fs << "distortion_coefficients" << ColumnMat({in.k1, in.k2, in.p1, in.p2, in.k3});
  Eigen::Vector3d rvec, tvec;
  RvecTvecFromWorldFromCam(c.world_from_cam, metres_per_unit, &rvec, &tvec);
  fs << "rvec" << ColumnMat({rvec.x(), rvec.y(), rvec.z()});
  fs << "tvec" << ColumnMat({tvec.x(), tvec.y(), tvec.z()});
}

}  // namespace

std::vector<ImportedCamera> ReadOpenCvCalibration(const std::string& text, const std::string& source_name,
                                                  const CalibrationReadOptions& options) {
  std::vector<ImportedCamera> cameras;
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) throw ParseError(source_name, 0, "not an OpenCV FileStorage file (XML, YAML or JSON)");
    const cv::FileNode root = fs.root();
    const std::string stem = std::filesystem::path(source_name).stem().string();
    if (!root["camera_matrix"].empty()) {
      cameras.push_back(ReadCamera(root, "", source_name, CameraNameOrDefault(options, 0, stem), options.metres_per_unit));
    } else if (!root["cameras"].empty()) {
      const cv::FileNode list = root["cameras"];
      if (!list.isSeq()) throw ParseError(source_name, 0, "cameras: expected a list of camera maps");
      size_t i = 0;
      for (const cv::FileNode& item : list) {
        const std::string ctx = fmt::format("cameras[{}]: ", i);
        if (!item.isMap()) throw ParseError(source_name, 0, ctx + "expected a map");
        cameras.push_back(ReadCamera(item, ctx, source_name, CameraNameOrDefault(options, i, fmt::format("cam_{}", i)),
                                     options.metres_per_unit));
        ++i;
      }
    } else {
      throw ParseError(source_name, 0, "camera_matrix: missing key (nor a 'cameras' list)");
    }
  } catch (const InputError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw ParseError(source_name, 0, fmt::format("not a valid OpenCV FileStorage file: {}", e.msg));
  } catch (const std::exception& e) {
    // OpenCV 4.6's parser lets standard exceptions out on some malformed files (a key that
    // starts with ':' gives std::length_error).
    throw ParseError(source_name, 0, fmt::format("not a valid OpenCV FileStorage file (OpenCV's parser: {})", e.what()));
  }
  CheckCameraNames(cameras, source_name);
  return cameras;
}

ImportedCamera ReadOpenCvCalibrationPair(const std::string& intrinsics_text, const std::string& intrinsics_source,
                                         const std::string& extrinsics_text, const std::string& extrinsics_source,
                                         const std::string& name, double metres_per_unit) {
  ImportedCamera camera = WithFileStorageRoot(intrinsics_text, intrinsics_source, [&](const cv::FileNode& root) {
    const cv::FileNode k_node = root["camera_matrix"];
    if (k_node.empty()) throw ParseError(intrinsics_source, 0, "camera_matrix: missing key");
    int rows = 0, cols = 0;
    const std::vector<double> k_values = ReadNumbers(k_node, intrinsics_source, "camera_matrix", &rows, &cols);
    if (rows != 3 || cols != 3)
      throw ParseError(intrinsics_source, 0, fmt::format("camera_matrix: expected a 3x3 matrix, got {}x{}", rows, cols));
    const Eigen::Matrix3d k = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k_values.data());
    const std::vector<double> dist =
        ReadVectorKey(root, "distortion_coefficients", "", intrinsics_source, {4, 5, 8, 12, 14});
    bool has_width = false, has_height = false;
    const int width = ReadOptionalInt(root, "image_width", "", intrinsics_source, &has_width);
    const int height = ReadOptionalInt(root, "image_height", "", intrinsics_source, &has_height);
    if (has_width != has_height)
      throw ParseError(intrinsics_source, 0, "image_width and image_height: expected both or neither");
    ImportedCamera c;
    c.name = name;
    c.image_size_known = has_width;
    c.intrinsics = IntrinsicsFromMatrix(k, dist, width, height, has_width, intrinsics_source, 0, name);
    return c;
  });
  camera.world_from_cam = WithFileStorageRoot(extrinsics_text, extrinsics_source, [&](const cv::FileNode& root) {
    const std::vector<double> rvec = ReadVectorKey(root, "rvec", "", extrinsics_source, {3});
    const std::vector<double> tvec = ReadVectorKey(root, "tvec", "", extrinsics_source, {3});
    return WorldFromCamFromRvecTvec(Eigen::Vector3d(rvec[0], rvec[1], rvec[2]),
                                    Eigen::Vector3d(tvec[0], tvec[1], tvec[2]), metres_per_unit);
  });
  return camera;
}

std::string FormatOpenCvCalibration(const std::vector<ImportedCamera>& cameras, double metres_per_unit,
                                    const std::string& extension) {
  MVTRACK_CHECK(!cameras.empty());
  const int format = extension == ".xml"    ? cv::FileStorage::FORMAT_XML
                     : extension == ".json" ? cv::FileStorage::FORMAT_JSON
                                            : cv::FileStorage::FORMAT_YAML;
  cv::FileStorage fs(extension, cv::FileStorage::WRITE | cv::FileStorage::MEMORY | format);
  MVTRACK_CHECK(fs.isOpened());
  if (cameras.size() == 1) {
    WriteCamera(fs, cameras[0], metres_per_unit);
  } else {
    fs << "cameras" << "[";
    for (const ImportedCamera& c : cameras) {
      fs << "{";
      WriteCamera(fs, c, metres_per_unit);
      fs << "}";
    }
    fs << "]";
  }
  return fs.releaseAndGetString();
}

}  // namespace mvtrack
