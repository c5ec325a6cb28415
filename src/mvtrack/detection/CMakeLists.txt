# module detection: see docs/architecture.md
mvtrack_add_library(NAME mvtrack_detection
  SRCS
    detection_checkpoint.cc
    detector.cc
    detector_backend.cc
    letterbox.cc
    onnx_graph_rewrite.cc
    onnx_model_info.cc
    video_detection.cc
    yolo_decode.cc
  PUBLIC_LINK mvtrack_io mvtrack_util opencv_core
  PRIVATE_LINK onnx_proto opencv_dnn opencv_videoio opencv_imgproc Threads::Threads)

mvtrack_add_test(NAME detection_test
  SRCS detection_test.cc
  LINK mvtrack_detection opencv_videoio opencv_imgproc)
mvtrack_add_test(NAME video_detection_test
  SRCS video_detection_test.cc
  LINK mvtrack_detection mvtrack_image opencv_videoio opencv_imgproc)
mvtrack_add_test(NAME onnx_metadata_test
  SRCS onnx_metadata_test.cc
  LINK mvtrack_detection)
mvtrack_add_test(NAME ultralytics_export_test
  SRCS ultralytics_export_test.cc
  LINK mvtrack_detection opencv_imgcodecs)
