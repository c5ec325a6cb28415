#pragma once
// `mvtrack annotate --from`: carries a camera's landmark clicks from another trial when the
// camera did not move, or moved only slightly. The two background images are registered by
// ORB features and a RANSAC homography (a webcam that is bumped mostly rotates, and a pure
// rotation maps images by a homography). Then, per camera:
//   - every clicked point moves less than `unchanged_px`: points taken over as they are;
//   - at most `max_carry_px`: points carried by the homography and marked for review;
//   - otherwise, or when registration fails: nothing is taken over, annotate by hand.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mvtrack/image/image.h"
#include "mvtrack/io/annotations.h"

namespace mvtrack {

struct ImageTransferOptions {
  int max_features = 4000;            // ORB keypoints per image
  double ratio_test = 0.8;            // Lowe's ratio for a match to count
  double ransac_threshold_px = 2.0;   // RANSAC inlier distance
  int min_inliers = 25;               // fewer: registration failed
  double min_inlier_ratio = 0.25;     // of the ratio-tested matches
  double unchanged_px = 0.5;          // largest point shift that counts as "did not move"
  double max_carry_px = 40.0;         // larger shifts are not carried

  template <typename V>
  void VisitFields(V& v) {
    v("max_features", max_features, "ORB keypoints per image");
    v("ratio_test", ratio_test, "Lowe's ratio for a feature match to count");
    v("ransac_threshold_px", ransac_threshold_px, "RANSAC inlier distance of the homography [px]");
    v("min_inliers", min_inliers, "fewer homography inliers: registration failed");
    v("min_inlier_ratio", min_inlier_ratio, "least share of inliers among the ratio-tested matches");
    v("unchanged_px", unchanged_px, "largest point shift that counts as 'did not move' [px]");
    v("max_carry_px", max_carry_px, "larger point shifts are not carried over [px]");
  }
  void Check() const;  // OptionError for non-positive values or ratios outside (0, 1]
};

struct ImageRegistration {
  bool ok = false;
  std::string failure;  // why not, when !ok
  Eigen::Matrix3d target_from_source = Eigen::Matrix3d::Identity();
  int num_matches = 0;  // after the ratio test
  int num_inliers = 0;
};

// Homography from `source` pixels to `target` pixels. Images of different sizes fail.
ImageRegistration RegisterImages(const ImageBgr8& source, const ImageBgr8& target,
                                 const ImageTransferOptions& options);

enum class TransferOutcome { kTakenOver, kCarried, kNotTransferred };
const char* TransferOutcomeName(TransferOutcome outcome);  // "taken over", "carried", "not transferred"

struct CameraTransfer {
  std::string camera;
  TransferOutcome outcome = TransferOutcome::kNotTransferred;
  std::string detail;          // one readable line for the report
  double max_shift_px = 0.0;   // largest movement of a clicked point under the homography
  int num_points = 0;          // clicked points taken over or carried
  ImageRegistration registration;
  CameraAnnotations points;    // the transferred annotations (empty unless transferred)
};

// Transfers `source` (clicked in `source_image`) into a trial whose background is
// `target_image`. Carried points that leave the image become null (not visible).
CameraTransfer TransferCameraAnnotations(const CameraAnnotations& source, const ImageBgr8& source_image,
                                         const ImageBgr8& target_image, const ImageTransferOptions& options);

}  // namespace mvtrack
