# module ui: the local web apps `mvtrack annotate` and `mvtrack view` (cpp-httplib server,
# JSON API, pages from web/ compiled in). Each app lists its own sources in its .cmake file.
include(${PROJECT_SOURCE_DIR}/cmake/mvtrack_embed.cmake)
include(annotate_sources.cmake)  # MVTRACK_UI_ANNOTATE_SRCS, MVTRACK_UI_ANNOTATE_TESTS
include(viewer_sources.cmake)    # MVTRACK_UI_VIEWER_SRCS, MVTRACK_UI_VIEWER_TESTS

mvtrack_add_library(NAME mvtrack_ui
  SRCS app_config_sections.cc embedded_assets.cc ${MVTRACK_UI_ANNOTATE_SRCS} ${MVTRACK_UI_VIEWER_SRCS}
  PUBLIC_LINK mvtrack_calibration mvtrack_io mvtrack_image mvtrack_camera mvtrack_util nlohmann_json::nlohmann_json
  PRIVATE_LINK mvtrack_evaluation mvtrack_plotting PkgConfig::CPPHTTPLIB ${OpenCV_LIBS})
mvtrack_embed_assets(TARGET mvtrack_ui DIR ${PROJECT_SOURCE_DIR}/web)

mvtrack_add_test(NAME ui_test
  SRCS embedded_assets_test.cc ${MVTRACK_UI_ANNOTATE_TESTS} ${MVTRACK_UI_VIEWER_TESTS}
  LINK mvtrack_ui mvtrack_simulation PkgConfig::CPPHTTPLIB)
