# Sources of `mvtrack annotate` and the shared web server core (owned by the annotate app),
# relative to src/mvtrack/ui.
set(MVTRACK_UI_ANNOTATE_SRCS
  annotate_requests.cc
  annotate_server.cc
  annotate_session.cc
  annotate_transfer.cc
  json_util.cc
  trial_file_guard.cc
  trial_images.cc
  web_access.cc
  web_server.cc
  web_worker_pool.cc)
set(MVTRACK_UI_ANNOTATE_TESTS
  annotate_requests_test.cc
  annotate_server_test.cc
  trial_file_guard_test.cc
  web_access_test.cc
  web_server_test.cc
  web_worker_pool_test.cc)
