# Sources of `mvtrack view` (owned by the viewer app), relative to src/mvtrack/ui.
set(MVTRACK_UI_VIEWER_SRCS
  frame_source.cc
  viewer_data.cc
  viewer_inputs.cc
  viewer_projection.cc
  viewer_server.cc)
set(MVTRACK_UI_VIEWER_TESTS
  frame_source_test.cc
  viewer_test.cc)
