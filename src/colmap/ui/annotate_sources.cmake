# Sources of `mvtrack annotate` and the shared web server core (owned by the annotate app),
# relative to src/colmap/ui.
set(MVTRACK_UI_ANNOTATE_SRCS
  json_util.cc
  trial_file_guard.cc
  web_server.cc)
set(MVTRACK_UI_ANNOTATE_TESTS
  web_server_test.cc)
