# module calibration: see docs/architecture.md
mvtrack_add_library(NAME mvtrack_calibration
  SRCS
    calibrate.cc
    calibration_image.cc
    calibration_options.cc
    checkerboard_calibration.cc
    checkerboard_files.cc
    intrinsics_refinement.cc
    intrinsics_report.cc
    joint_solver.cc
    mount_calibration.cc
    mount_calibration_clicks.cc
    mount_calibration_refine.cc
    mount_calibration_search.cc
    observations.cc
    pnp_initialization.cc
    report.cc
    solver_setup.cc
  PUBLIC_LINK mvtrack_io mvtrack_image mvtrack_camera Ceres::ceres
  PRIVATE_LINK mvtrack_util opencv_calib3d opencv_imgproc opencv_imgcodecs opencv_videoio)

mvtrack_add_test(NAME calibration_test
  SRCS calibration_image_test.cc calibrate_test.cc calibrate_bound_test.cc calibrate_real_test.cc
    intrinsics_refinement_test.cc checkerboard_calibration_test.cc
    mount_calibration_test.cc mount_calibration_clicks_test.cc
  LINK mvtrack_calibration opencv_imgcodecs opencv_imgproc)
