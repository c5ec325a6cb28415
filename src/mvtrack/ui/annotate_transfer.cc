#include "mvtrack/ui/annotate_transfer.h"

#include <algorithm>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

cv::Mat Gray(const ImageBgr8& image) {
  const cv::Mat bgr(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * p.homogeneous();
  return q.hnormalized();
}

}  // namespace

void ImageTransferOptions::Check() const {
  MVTRACK_CHECK_OPTION(max_features > 0 && min_inliers >= 4, "transfer: max_features > 0 and min_inliers >= 4 required");
  MVTRACK_CHECK_OPTION(ratio_test > 0.0 && ratio_test <= 1.0, "transfer: ratio_test must be in (0, 1]");
  MVTRACK_CHECK_OPTION(min_inlier_ratio > 0.0 && min_inlier_ratio <= 1.0, "transfer: min_inlier_ratio must be in (0, 1]");
  MVTRACK_CHECK_OPTION(ransac_threshold_px > 0.0 && unchanged_px > 0.0 && max_carry_px >= unchanged_px,
                       "transfer: thresholds must be positive and max_carry_px >= unchanged_px");
}

ImageRegistration RegisterImages(const ImageBgr8& source, const ImageBgr8& target,
                                 const ImageTransferOptions& options) {
  ImageRegistration result;
  if (source.empty() || target.empty() || source.width != target.width || source.height != target.height) {
    result.failure = fmt::format("image sizes differ ({}x{} vs {}x{})", source.width, source.height, target.width,
                                 target.height);
    return result;
  }
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(options.max_features);
  std::vector<cv::KeyPoint> source_keys, target_keys;
  cv::Mat source_desc, target_desc;
  orb->detectAndCompute(Gray(source), cv::noArray(), source_keys, source_desc);
  orb->detectAndCompute(Gray(target), cv::noArray(), target_keys, target_desc);
  if (source_desc.empty() || target_desc.empty()) {
    result.failure = "no features found";
    return result;
  }
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(source_desc, target_desc, knn, 2);
  std::vector<cv::Point2f> from, to;
  for (const auto& pair : knn) {
    if (pair.size() < 2 || pair[0].distance >= options.ratio_test * pair[1].distance) continue;
    from.push_back(source_keys[pair[0].queryIdx].pt);
    to.push_back(target_keys[pair[0].trainIdx].pt);
  }
  result.num_matches = static_cast<int>(from.size());
  if (result.num_matches < options.min_inliers) {
    result.failure = fmt::format("only {} feature matches (need {})", result.num_matches, options.min_inliers);
    return result;
  }
  cv::Mat inlier_mask;
  const cv::Mat h = cv::findHomography(from, to, cv::RANSAC, options.ransac_threshold_px, inlier_mask, 5000, 0.999);
  result.num_inliers = h.empty() ? 0 : cv::countNonZero(inlier_mask);
  if (h.empty() || result.num_inliers < options.min_inliers ||
      result.num_inliers < options.min_inlier_ratio * result.num_matches) {
    result.failure = fmt::format("{} of {} matches agree on one transform", result.num_inliers, result.num_matches);
    return result;
  }
  // Refit on the inliers only (RANSAC's model comes from a minimal sample plus inliers).
  std::vector<cv::Point2f> from_in, to_in;
  for (int i = 0; i < inlier_mask.rows; ++i)
    if (inlier_mask.at<uchar>(i)) {
      from_in.push_back(from[i]);
      to_in.push_back(to[i]);
    }
  const cv::Mat refined = cv::findHomography(from_in, to_in, 0);
  const cv::Mat& best = refined.empty() ? h : refined;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) result.target_from_source(r, c) = best.at<double>(r, c);
  result.ok = true;
  return result;
}

const char* TransferOutcomeName(TransferOutcome outcome) {
  switch (outcome) {
    case TransferOutcome::kTakenOver: return "taken over";
    case TransferOutcome::kCarried: return "carried";
    case TransferOutcome::kNotTransferred: return "not transferred";
  }
  return "?";
}

CameraTransfer TransferCameraAnnotations(const CameraAnnotations& source, const ImageBgr8& source_image,
                                         const ImageBgr8& target_image, const ImageTransferOptions& options) {
  CameraTransfer transfer;
  transfer.camera = source.camera;
  if (source.NumAnnotated() == 0) {
    transfer.detail = "no clicked points in the other trial";
    return transfer;
  }
  transfer.registration = RegisterImages(source_image, target_image, options);
  if (!transfer.registration.ok) {
    transfer.detail = "images not registered: " + transfer.registration.failure + "; annotate by hand";
    return transfer;
  }
  const Eigen::Matrix3d& h = transfer.registration.target_from_source;
  for (const PointAnnotation& point : source.points)
    if (point.pixel) transfer.max_shift_px = std::max(transfer.max_shift_px, (Apply(h, *point.pixel) - *point.pixel).norm());
  const int inliers = transfer.registration.num_inliers;
  if (transfer.max_shift_px > options.max_carry_px) {
    transfer.detail = fmt::format("camera moved by up to {:.1f} px (more than {:.0f}); annotate by hand",
                                  transfer.max_shift_px, options.max_carry_px);
    return transfer;
  }
  const bool unchanged = transfer.max_shift_px < options.unchanged_px;
  transfer.outcome = unchanged ? TransferOutcome::kTakenOver : TransferOutcome::kCarried;
  transfer.points.camera = source.camera;
  for (PointAnnotation point : source.points) {
    point.line = 0;
    if (point.pixel && !unchanged) {
      const Eigen::Vector2d moved = Apply(h, *point.pixel);
      const bool inside = moved.x() >= 0 && moved.y() >= 0 && moved.x() <= target_image.width && moved.y() <= target_image.height;
      point.pixel = inside ? std::optional<Eigen::Vector2d>(moved) : std::nullopt;
    }
    if (point.pixel) ++transfer.num_points;
    transfer.points.points.push_back(point);
  }
  transfer.detail = unchanged
      ? fmt::format("camera did not move (shift < {:.1f} px, {} inlier matches): {} points taken over",
                    options.unchanged_px, inliers, transfer.num_points)
      : fmt::format("camera moved by up to {:.1f} px ({} inlier matches): {} points carried, review them",
                    transfer.max_shift_px, inliers, transfer.num_points);
  return transfer;
}

}  // namespace mvtrack
