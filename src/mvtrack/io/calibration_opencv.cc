// OpenCV FileStorage calibrations (XML, YAML, JSON). Written by cv::FileStorage itself, so
// every file written here loads in OpenCV; read by our own parser (opencv_storage.h), since
// OpenCV 4.6's aborts the process on some malformed files.

#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "mvtrack/io/calibration_import.h"
#include "mvtrack/io/calibration_util.h"
#include "mvtrack/io/opencv_matrix.h"
#include "mvtrack/io/opencv_storage.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

const StorageNode& RequireKey(const StorageNode& parent, const char* key, const std::string& context,
                              const std::string& source) {
  const StorageNode* node = parent.Find(key);
  if (!node) throw ParseError(source, parent.line, fmt::format("{}{}: missing key", context, key));
  return *node;
}

std::vector<double> ReadVectorKey(const StorageNode& parent, const char* key, const std::string& context,
                                  const std::string& source, std::initializer_list<int> allowed_sizes) {
  const StorageNode& node = RequireKey(parent, key, context, source);
  const StorageMatrix m = ReadStorageMatrix(node, source, context + key);
  bool size_ok = false;
  for (int n : allowed_sizes) size_ok = size_ok || static_cast<int>(m.values.size()) == n;
  if ((m.rows != 1 && m.cols != 1) || !size_ok) {
    std::string sizes;
    for (int n : allowed_sizes) sizes += (sizes.empty() ? "" : " or ") + std::to_string(n);
    throw ParseError(source, node.line, fmt::format("{}{}: expected a vector of {} numbers, got a {}x{} matrix",
                                                    context, key, sizes, m.rows, m.cols));
  }
  return m.values;
}

Eigen::Matrix3d ReadCameraMatrix(const StorageNode& parent, const std::string& context, const std::string& source,
                                 int* line) {
  const StorageNode& node = RequireKey(parent, "camera_matrix", context, source);
  const StorageMatrix m = ReadStorageMatrix(node, source, context + "camera_matrix");
  if (m.rows != 3 || m.cols != 3)
    throw ParseError(source, node.line,
                     fmt::format("{}camera_matrix: expected a 3x3 matrix, got {}x{}", context, m.rows, m.cols));
  *line = node.line;
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.values.data());
}

int ReadOptionalInt(const StorageNode& parent, const char* key, const std::string& context, const std::string& source,
                    bool* present) {
  const StorageNode* node = parent.Find(key);
  *present = node != nullptr;
  if (!node) return 0;
  if (node->kind != StorageNode::Kind::kInt || node->integer < std::numeric_limits<int>::min() ||
      node->integer > std::numeric_limits<int>::max())
    throw ParseError(source, node->line, fmt::format("{}{}: expected an integer", context, key));
  return static_cast<int>(node->integer);
}

// The camera matrix, distortion and image size of `node` (a file's top level or a camera map).
Intrinsics ReadIntrinsics(const StorageNode& node, const std::string& context, const std::string& source,
                          const std::string& name, bool* image_size_known) {
  int k_line = 0;
  const Eigen::Matrix3d k = ReadCameraMatrix(node, context, source, &k_line);
  const std::vector<double> dist = ReadVectorKey(node, "distortion_coefficients", context, source, {4, 5, 8, 12, 14});
  bool has_width = false, has_height = false;
  const int width = ReadOptionalInt(node, "image_width", context, source, &has_width);
  const int height = ReadOptionalInt(node, "image_height", context, source, &has_height);
  if (has_width != has_height)
    throw ParseError(source, node.line, fmt::format("{}image_width and image_height: expected both or neither", context));
  *image_size_known = has_width;
  return IntrinsicsFromMatrix(k, dist, width, height, has_width, source, k_line, name);
}

Rigid3d ReadPose(const StorageNode& node, const std::string& context, const std::string& source,
                 double metres_per_unit) {
  const std::vector<double> rvec = ReadVectorKey(node, "rvec", context, source, {3});
  const std::vector<double> tvec = ReadVectorKey(node, "tvec", context, source, {3});
  return WorldFromCamFromRvecTvec(Eigen::Vector3d(rvec[0], rvec[1], rvec[2]),
                                  Eigen::Vector3d(tvec[0], tvec[1], tvec[2]), metres_per_unit);
}

ImportedCamera ReadCamera(const StorageNode& node, const std::string& context, const std::string& source,
                          const std::string& default_name, double metres_per_unit) {
  ImportedCamera camera;
  const StorageNode* name = node.Find("camera_name");
  if (name && name->kind != StorageNode::Kind::kString)
    throw ParseError(source, name->line, fmt::format("{}camera_name: expected a string", context));
  camera.name = name ? name->text : default_name;
  camera.intrinsics = ReadIntrinsics(node, context, source, context.empty() ? camera.name : context.substr(0, context.size() - 2),
                                     &camera.image_size_known);
  camera.world_from_cam = ReadPose(node, context, source, metres_per_unit);
  return camera;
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
  const StorageNode root = ParseOpenCvStorage(text, source_name);
  const std::string stem = std::filesystem::path(source_name).stem().string();
  std::vector<ImportedCamera> cameras;
  if (root.Find("camera_matrix")) {
    cameras.push_back(ReadCamera(root, "", source_name, CameraNameOrDefault(options, 0, stem), options.metres_per_unit));
  } else if (const StorageNode* list = root.Find("cameras")) {
    if (list->kind != StorageNode::Kind::kSeq)
      throw ParseError(source_name, list->line, "cameras: expected a list of camera maps");
    for (size_t i = 0; i < list->items.size(); ++i) {
      const StorageNode& item = list->items[i];
      const std::string ctx = fmt::format("cameras[{}]: ", i);
      if (item.kind != StorageNode::Kind::kMap) throw ParseError(source_name, item.line, ctx + "expected a map");
      cameras.push_back(ReadCamera(item, ctx, source_name, CameraNameOrDefault(options, i, fmt::format("cam_{}", i)),
                                   options.metres_per_unit));
    }
  } else {
    throw ParseError(source_name, 0, "camera_matrix: missing key (nor a 'cameras' list)");
  }
  CheckCameraNames(cameras, source_name);
  return cameras;
}

ImportedCamera ReadOpenCvCalibrationPair(const std::string& intrinsics_text, const std::string& intrinsics_source,
                                         const std::string& extrinsics_text, const std::string& extrinsics_source,
                                         const std::string& name, double metres_per_unit) {
  ImportedCamera camera;
  camera.name = name;
  camera.intrinsics = ReadIntrinsics(ParseOpenCvStorage(intrinsics_text, intrinsics_source), "", intrinsics_source,
                                     name, &camera.image_size_known);
  camera.world_from_cam =
      ReadPose(ParseOpenCvStorage(extrinsics_text, extrinsics_source), "", extrinsics_source, metres_per_unit);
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
