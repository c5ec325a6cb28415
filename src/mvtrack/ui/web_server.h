#pragma once
// The small HTTP server core of the local web apps (`mvtrack annotate`, `mvtrack view`): a
// cpp-httplib server bound to loopback that serves the embedded pages (web/, see
// embedded_assets.h) and a JSON API. httplib stays private to this file's .cc.
//
// How an app adds its routes (see annotate_server.cc for a full example):
//
//   WebServer server(options);                        // WebServerOptions{host, port, ...}
//   server.ServeAssets("/view/", "view/");            // web/view/* at /view/...; "/" redirects
//   server.AddJsonGet("/api/trial", [&](const HttpRequest&) { return Json{{"prefix", p}}; });
//   server.AddJsonPut(R"(/api/track/(\d+))", [&](const HttpRequest& request, const Json& body) {
//     const int id = std::stoi(request.matches.at(1));       // regex captures of the pattern
//     const double t = JsonNumber(body, "t_s");              // json_util.h: typed field access
//     return Json{{"ok", true}};
//   });
//   server.AddBinaryGet(R"(/api/image/([\w-]+)\.png)", [&](const HttpRequest& request) {
//     return BinaryBody{"image/png", EncodePngAsString(...)};
//   });
//   const int port = server.Bind();                   // port 0 picks a free one
//   std::cout << server.Url("/view/") << "\n";       // the one line tests wait for
//   server.Run();                                     // until SIGINT/SIGTERM or Stop()
//
// Errors thrown by a handler become JSON {"error": "..."} responses: NotFoundError → 404,
// other InputError (bad JSON, wrong field types, bad values) → 400, anything else (a bug) →
// 500 and an error log line. The server never dies of a handler's exception. Bodies above
// max_body_bytes get 413. Handlers run on httplib's worker threads, concurrently: an app
// guards its own state with a mutex.
//
// Trial files are served only through TrialFileGuard (trial_file_guard.h).

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvtrack/util/error.h"

namespace mvtrack {

using Json = nlohmann::json;

// A resource that does not exist (HTTP 404).
class NotFoundError : public InputError {
 public:
  using InputError::InputError;
};

struct WebServerOptions {
  // Loopback by default: the apps read trial files and must not be reachable from the net.
  std::string host = "127.0.0.1";
  int port = 0;  // 0: the system picks a free port (see WebServer::port())
  // Request bodies above this many bytes are refused with 413.
  int max_body_bytes = 16 * 1024 * 1024;
  // Worker threads of the server.
  int num_threads = 4;

  template <typename V>
  void VisitFields(V& v) {
    v("host", host, "listen address (loopback: not reachable from the network)");
    v("port", port, "TCP port (0: a free port)");
    v("max_body_bytes", max_body_bytes, "request bodies above this are refused with 413 [bytes]");
    v("num_threads", num_threads, "server worker threads");
  }
  // Throws OptionError for an empty host, a port outside 0..65535, non-positive sizes.
  void Check() const;
};

struct HttpRequest {
  std::string method;
  std::string path;
  std::vector<std::string> matches;  // [0] the whole path, then the pattern's regex captures
  std::vector<std::pair<std::string, std::string>> query;  // decoded query parameters
  std::string body;

  // The query parameter `name`, or nullptr.
  const std::string* Query(const std::string& name) const;
};

struct BinaryBody {
  std::string content_type;  // e.g. "image/png"
  std::string bytes;
};

using JsonGetHandler = std::function<Json(const HttpRequest&)>;
using JsonBodyHandler = std::function<Json(const HttpRequest&, const Json& body)>;
using BinaryGetHandler = std::function<BinaryBody(const HttpRequest&)>;

class WebServer {
 public:
  // Throws OptionError for bad options.
  explicit WebServer(const WebServerOptions& options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Serves the embedded files under web/`asset_dir` (e.g. "annotate/") at `url_prefix`
  // (e.g. "/annotate/"; the prefix itself serves index.html), and web/common/ at /common/.
  // The first call also redirects "/" to `url_prefix`.
  void ServeAssets(const std::string& url_prefix, const std::string& asset_dir);

  // `pattern` is an ECMAScript regex matched against the whole path (httplib semantics).
  void AddJsonGet(const std::string& pattern, JsonGetHandler handler);
  // The body must be valid JSON (else 400) within max_body_bytes (else 413).
  void AddJsonPost(const std::string& pattern, JsonBodyHandler handler);
  void AddJsonPut(const std::string& pattern, JsonBodyHandler handler);
  void AddBinaryGet(const std::string& pattern, BinaryGetHandler handler);

  // Binds the listening socket; returns the port. Throws FileError when binding fails (port
  // in use, bad host). Call once, before Run().
  int Bind();
  int port() const { return port_; }
  // "http://<host>:<port><path>".
  std::string Url(const std::string& path = "/") const;

  // Serves until Stop() or, when `stop_on_signals`, SIGINT/SIGTERM (handlers installed for
  // the duration of the call, previous ones restored afterwards). Calls Bind() if needed.
  void Run(bool stop_on_signals = true);
  // Thread-safe; Run() returns soon after. Safe to call before Run() or twice.
  void Stop();

 private:
  struct Impl;
  WebServerOptions options_;
  std::unique_ptr<Impl> impl_;
  int port_ = -1;
  bool redirect_root_set_ = false;
};

}  // namespace mvtrack
