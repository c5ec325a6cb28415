# module image: 8-bit BGR images, PNG encoding, median backgrounds of videos (OpenCV private).
mvtrack_add_library(NAME mvtrack_image
  SRCS image.cc
  PRIVATE_LINK mvtrack_util opencv_core opencv_imgcodecs opencv_videoio)

mvtrack_add_test(NAME image_test
  SRCS image_test.cc
  LINK mvtrack_image mvtrack_util)
