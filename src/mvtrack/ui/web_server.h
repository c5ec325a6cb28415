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
//   std::cout << server.OwnerUrl("/view/") << "\n";  // the one line tests wait for
//   server.Run();                                     // until SIGINT/SIGTERM or Stop()
//
// Only the person who started the server may use it (web_access.h has the whole model):
// loopback only; the Host header must name the bound address; a per-run random token rides
// in the printed URL, http://127.0.0.1:PORT/view/?token=T, whose first load sets the cookie
// mvtrack_token_PORT (HttpOnly, SameSite=Strict) that every request but the static pages
// needs; POST/PUT/DELETE also need the server's own Origin; no CORS headers, OPTIONS is 405.
// Refusals are 403 (405 for methods) with a JSON {"error": "..."} and a warning in the log.
// Every answer carries Content-Security-Policy (same origin only, no framing),
// Cross-Origin-Resource-Policy: same-origin, X-Content-Type-Options: nosniff and
// Referrer-Policy: no-referrer.
//
// Errors thrown by a handler become JSON {"error": "..."} responses: NotFoundError → 404,
// other InputError (bad JSON, wrong field types, bad values) → 400, anything else (a bug) →
// 500 and an error log line. The server never dies of a handler's exception. Bodies above
// max_body_bytes get 413. Handlers run on `num_threads` worker threads, concurrently (an app
// guards its own state with a mutex); at most `max_queued_connections` accepted connections
// wait for a worker (web_worker_pool.h), and a connection idle for `idle_timeout_s` is closed.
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
  // Loopback only: the apps read trial files and must not be reachable from the net.
  std::string host = "127.0.0.1";
  int port = 0;  // 0: the system picks a free port (see WebServer::port())
  // Request bodies above this many bytes are refused with 413.
  int max_body_bytes = 16 * 1024 * 1024;
  // Worker threads: connections served at once (a browser opens up to 6 per server).
  int num_threads = 8;
  // Accepted connections that may wait for a worker; beyond, the server stops accepting.
  int max_queued_connections = 64;
  // A connection that sends nothing for this long (mid-request or between requests) is closed.
  int idle_timeout_s = 5;

  template <typename V>
  void VisitFields(V& v) {
    v("host", host, "listen address: a loopback address (127.0.0.1, ::1, localhost); the server refuses others");
    v("port", port, "TCP port (0: a free port)");
    v("max_body_bytes", max_body_bytes, "request bodies above this are refused with 413 [bytes]");
    v("num_threads", num_threads, "server worker threads: connections served at once");
    v("max_queued_connections", max_queued_connections,
      "accepted connections waiting for a worker; beyond this the server stops accepting until one is free");
    v("idle_timeout_s", idle_timeout_s, "a connection that sends nothing for this long is closed [s]");
  }
  // Throws OptionError for a host that is not loopback, a port outside 0..65535, non-positive
  // sizes, counts or timeouts.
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
  // The first call also redirects "/" to `url_prefix`. These are the static pages: the only
  // requests served without the access token. Call before Bind().
  void ServeAssets(const std::string& url_prefix, const std::string& asset_dir);

  // `pattern` is an ECMAScript regex matched against the whole path (httplib semantics).
  // Every route needs the access token (and POST/PUT the server's Origin).
  void AddJsonGet(const std::string& pattern, JsonGetHandler handler);
  // The body must be valid JSON (else 400) within max_body_bytes (else 413).
  void AddJsonPost(const std::string& pattern, JsonBodyHandler handler);
  void AddJsonPut(const std::string& pattern, JsonBodyHandler handler);
  void AddBinaryGet(const std::string& pattern, BinaryGetHandler handler);

  // Binds the listening socket; returns the port. Throws FileError when binding fails (port
  // in use, bad host). Call once, before Run().
  int Bind();
  int port() const { return port_; }
  // "http://<host>:<port><path>" (no token: what the logs show).
  std::string Url(const std::string& path = "/") const;
  // Url(path) + "?token=<token>": the URL to print for the owner. Its first load sets the
  // access cookie (web_access.h). Call after Bind().
  std::string OwnerUrl(const std::string& path = "/") const;
  // This run's access token and the Cookie header a script sends ("mvtrack_token_PORT=...").
  const std::string& token() const { return token_; }
  std::string CookieHeader() const;  // after Bind()

  // Serves until Stop() or, when `stop_on_signals`, SIGINT/SIGTERM (handlers installed for
  // the duration of the call, previous ones restored afterwards). Calls Bind() if needed.
  void Run(bool stop_on_signals = true);
  // Thread-safe; Run() returns soon after. Safe to call before Run() or twice.
  void Stop();

 private:
  struct Impl;
  WebServerOptions options_;
  std::unique_ptr<Impl> impl_;
  std::string token_;
  int port_ = -1;
  bool redirect_root_set_ = false;
};

}  // namespace mvtrack
