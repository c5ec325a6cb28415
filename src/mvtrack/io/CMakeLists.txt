# The built-in presets are compiled in so `mvtrack demo` and `--config people.yaml` work from
# any folder.
file(READ ${PROJECT_SOURCE_DIR}/configs/tsd.yaml MVTRACK_TSD_CONFIG_YAML)
file(READ ${PROJECT_SOURCE_DIR}/configs/people.yaml MVTRACK_PEOPLE_CONFIG_YAML)
file(READ ${PROJECT_SOURCE_DIR}/configs/paper.yaml MVTRACK_PAPER_CONFIG_YAML)
configure_file(builtin_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/tsd.yaml
  ${PROJECT_SOURCE_DIR}/configs/people.yaml ${PROJECT_SOURCE_DIR}/configs/paper.yaml)

mvtrack_add_library(NAME mvtrack_io
  SRCS
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cc
    annotations.cc
    calibration_files.cc
    calibration_import.cc
    calibration_opencv.cc
    calibration_pmatrix.cc
    calibration_toml.cc
    calibration_util.cc
    camera_poses.cc
    config_sections.cc
    cmc_import.cc
    csv_reader.cc
    detections.cc
    format_util.cc
    ground_truth.cc
    imported_trial.cc
    mot.cc
    motive_csv.cc
    opencv_matrix.cc
    opencv_storage.cc
    reference_trajectories.cc
    rig_cameras.cc
    scene_config.cc
    trajectories.cc
    trajectories_csv.cc
    trial.cc
    yaml_event_reader.cc
    text_fields.cc
    ultralytics_labels.cc
    wildtrack_import.cc
    yaml_util.cc
  PUBLIC_LINK mvtrack_camera mvtrack_util yaml-cpp
  PRIVATE_LINK PkgConfig::LIBYAML opencv_core PkgConfig::TOMLPLUSPLUS PkgConfig::TINYXML2)

mvtrack_add_test(NAME io_test
  SRCS scene_config_test.cc trial_test.cc
    annotations_test.cc camera_poses_test.cc detections_test.cc reference_trajectories_test.cc
    ground_truth_test.cc trajectories_test.cc
  LINK mvtrack_io)

mvtrack_add_test(NAME io_interop_test
  SRCS calibration_import_test.cc calibration_errors_test.cc dataset_import_test.cc mot_test.cc
    opencv_matrix_test.cc opencv_storage_test.cc ultralytics_labels_test.cc
  LINK mvtrack_io opencv_calib3d)
