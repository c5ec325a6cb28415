#include "mvtrack/ui/web_server.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <exception>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "mvtrack/ui/embedded_assets.h"
#include "mvtrack/ui/json_util.h"
#include "mvtrack/ui/web_access.h"
#include "mvtrack/ui/web_worker_pool.h"
#include "mvtrack/util/logging.h"

// After Eigen (through json_util.h): httplib's system headers define macros Eigen's kernels
// trip over when they come first.
#include <httplib.h>

namespace mvtrack {
namespace {

// Set by the signal handler, read by Run()'s watcher; a plain flag is all a handler may touch.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

constexpr auto kStopPollInterval = std::chrono::milliseconds(50);

// On every answer. The pages load only their own scripts, styles and images and may not be
// framed (clickjacking); no other origin may embed an answer, not even as an <img>.
const httplib::Headers kSecurityHeaders = {
    {"Content-Security-Policy",
     "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; object-src 'none'; "
     "base-uri 'none'; form-action 'self'; frame-ancestors 'none'"},
    {"Cross-Origin-Resource-Policy", "same-origin"},
    {"X-Content-Type-Options", "nosniff"},
    {"X-Frame-Options", "DENY"},
    {"Referrer-Policy", "no-referrer"},
};

// httplib's task queue on a WorkerPool: a fixed number of threads and a bounded queue.
class BoundedTaskQueue : public httplib::TaskQueue {
 public:
  BoundedTaskQueue(int num_threads, int max_queued, const std::atomic<bool>* stop)
      : pool_(num_threads, max_queued, stop) {}
  void enqueue(std::function<void()> fn) override { pool_.Enqueue(std::move(fn)); }
  void shutdown() override { pool_.Shutdown(); }

 private:
  WorkerPool pool_;
};

void SetJsonError(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  response.set_content(DumpJson(Json{{"error", message}}), "application/json");
}

// The request target for the log: as sent (still percent-encoded, so no control bytes), the
// access token's value left out.
std::string LogTarget(const httplib::Request& raw) {
  std::string target = raw.target;
  const size_t query = target.find('?');
  for (size_t at = target.find("token=", query); query != std::string::npos && at != std::string::npos;
       at = target.find("token=", at + 1)) {
    if (target[at - 1] != '?' && target[at - 1] != '&') continue;
    const size_t end = std::min(target.find('&', at), target.size());
    target.replace(at + 6, end - at - 6, "...");
  }
  return target;
}

HttpRequest ToHttpRequest(const httplib::Request& raw) {
  HttpRequest request;
  request.method = raw.method;
  request.path = raw.path;
  for (const auto& match : raw.matches) request.matches.push_back(match.str());
  for (const auto& [key, value] : raw.params) request.query.emplace_back(key, value);
  request.body = raw.body;
  return request;
}

// Runs `body` and turns every exception into a JSON error response with its status code.
template <typename Body>
void Guarded(const httplib::Request& raw, httplib::Response& response, Body&& body) {
  try {
    body();
  } catch (const NotFoundError& e) {
    SetJsonError(response, 404, e.what());
  } catch (const InputError& e) {
    SetJsonError(response, 400, e.what());
  } catch (const std::exception& e) {
    MVTRACK_LOG_ERROR("web server: {} {}: internal error: {}", raw.method, LogTarget(raw), e.what());
    SetJsonError(response, 500, std::string("internal error (please report): ") + e.what());
  }
}

// Whether the request says it has a body (which the pre-routing handler runs before).
bool HasBody(const httplib::Request& raw) {
  return raw.has_header("Transfer-Encoding") ||
         (raw.has_header("Content-Length") && raw.get_header_value("Content-Length") != "0");
}

// A refusal that also ends the connection: the request's body was not read, and on a kept-
// alive connection httplib would read it as the next request. The content provider writes the
// whole answer and then reports failure, which makes httplib close the socket.
void SetClosingJsonError(httplib::Response& response, int status, const std::string& message) {
  auto body = std::make_shared<const std::string>(DumpJson(Json{{"error", message}}));
  response.status = status;
  response.set_header("Connection", "close");
  response.set_content_provider(body->size(), "application/json",
                                [body](size_t offset, size_t length, httplib::DataSink& sink) {
                                  sink.write(body->data() + offset, length);
                                  return false;
                                });
}

// The header's value when it is given exactly once.
std::optional<std::string> SingleHeader(const httplib::Request& raw, const char* name) {
  if (raw.get_header_value_count(name) != 1) return std::nullopt;
  return raw.get_header_value(name);
}

AccessRequest ToAccessRequest(const httplib::Request& raw) {
  AccessRequest request;
  request.method = raw.method;
  request.path = raw.path;
  request.host = SingleHeader(raw, "Host");
  request.origin = SingleHeader(raw, "Origin");
  request.cookie = SingleHeader(raw, "Cookie");
  request.sec_fetch_site = SingleHeader(raw, "Sec-Fetch-Site");
  const size_t tokens = raw.get_param_value_count("token");
  if (tokens == 1) request.token_query = raw.get_param_value("token");
  if (tokens > 1) request.token_query = "";  // several: none of them counts
  return request;
}

// Decides whether the request may go on (true); else fills the redirect or refusal (false).
bool ApplyAccessPolicy(const WebAccessPolicy& access, const httplib::Request& raw, httplib::Response& response) {
  const AccessDecision decision = access.Decide(ToAccessRequest(raw));
  if (decision.allowed()) return true;
  if (decision.status == 303) {
    response.status = 303;
    response.set_header("Location", decision.location);
    response.set_header("Set-Cookie", decision.set_cookie);
    response.set_header("Cache-Control", "no-store");
    return false;
  }
  MVTRACK_LOG_WARN("web server: refused {} {} ({}): {}", raw.method, LogTarget(raw), decision.status, decision.reason);
  if (decision.status == 405) response.set_header("Allow", "GET, HEAD, POST, PUT, DELETE");
  if (HasBody(raw)) {
    SetClosingJsonError(response, decision.status, decision.reason);
  } else {
    SetJsonError(response, decision.status, decision.reason);
  }
  return false;
}

}  // namespace

void WebServerOptions::Check() const {
  MVTRACK_CHECK_OPTION(IsLoopbackHost(host),
                       "web server: host must be a loopback address (127.0.0.1, ::1 or localhost), got '{}': "
                       "the apps serve trial files and must not be reachable from the network",
                       host);
  MVTRACK_CHECK_OPTION(port >= 0 && port <= 65535, "web server: port must be in 0..65535, got {}", port);
  MVTRACK_CHECK_OPTION(max_body_bytes > 0, "web server: max_body_bytes must be positive, got {}", max_body_bytes);
  MVTRACK_CHECK_OPTION(num_threads > 0, "web server: num_threads must be positive, got {}", num_threads);
  MVTRACK_CHECK_OPTION(max_queued_connections > 0, "web server: max_queued_connections must be positive, got {}",
                       max_queued_connections);
  MVTRACK_CHECK_OPTION(idle_timeout_s > 0, "web server: idle_timeout_s must be positive, got {}", idle_timeout_s);
}

const std::string* HttpRequest::Query(const std::string& name) const {
  for (const auto& [key, value] : query)
    if (key == name) return &value;
  return nullptr;
}

struct WebServer::Impl {
  httplib::Server server;
  std::atomic<bool> stop_requested{false};
  bool common_served = false;
  std::vector<std::string> static_prefixes;  // ServeAssets'
  std::unique_ptr<WebAccessPolicy> access;   // made by Bind(), read by every request
};

WebServer::WebServer(const WebServerOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  token_ = NewAccessToken();
  auto& server = impl_->server;
  server.new_task_queue = [this] {
    return new BoundedTaskQueue(options_.num_threads, options_.max_queued_connections, &impl_->stop_requested);
  };
  server.set_read_timeout(options_.idle_timeout_s, 0);
  server.set_keep_alive_timeout(options_.idle_timeout_s);
  server.set_default_headers(kSecurityHeaders);
  // Before routing and before a body is read: a refused request costs no handler and no body.
  server.set_pre_routing_handler([impl = impl_.get()](const httplib::Request& raw, httplib::Response& response) {
    MVTRACK_CHECK_MSG(impl->access != nullptr, "request before Bind()");
    return ApplyAccessPolicy(*impl->access, raw, response) ? httplib::Server::HandlerResponse::Unhandled
                                                          : httplib::Server::HandlerResponse::Handled;
  });
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind the same port
  // silently; SO_REUSEADDR alone keeps restarts quick and a taken port an error.
  server.set_socket_options([](socket_t socket) {
    int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server.set_payload_max_length(static_cast<size_t>(options_.max_body_bytes));
  // Error statuses that no handler filled (unknown routes, 413 from httplib) get a JSON body.
  server.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& response) {
        if (!response.body.empty() || response.has_header("Content-Type"))
          return httplib::Server::HandlerResponse::Unhandled;
        const std::string message = response.status == 404   ? "not found"
                                    : response.status == 413 ? "request body too large"
                                                             : "request failed";
        SetJsonError(response, response.status, message);
        return httplib::Server::HandlerResponse::Handled;
      }));
  server.set_exception_handler([](const httplib::Request& raw, httplib::Response& response, std::exception_ptr) {
    MVTRACK_LOG_ERROR("web server: {} {}: unhandled exception", raw.method, LogTarget(raw));
    SetJsonError(response, 500, "internal error (please report)");
  });
  server.set_logger([](const httplib::Request& raw, const httplib::Response& response) {
    MVTRACK_LOG_DEBUG("web server: {} {} -> {}", raw.method, LogTarget(raw), response.status);
  });
}

WebServer::~WebServer() { Stop(); }

void WebServer::ServeAssets(const std::string& url_prefix, const std::string& asset_dir) {
  MVTRACK_CHECK(!url_prefix.empty() && url_prefix.front() == '/' && url_prefix.back() == '/');
  MVTRACK_CHECK_MSG(port_ < 0, "ServeAssets after Bind()");
  impl_->static_prefixes.push_back(url_prefix);
  const auto serve = [](const std::string& dir) {
    return [dir](const httplib::Request& raw, httplib::Response& response) {
      Guarded(raw, response, [&] {
        std::string path = dir + raw.matches[1].str();
        if (path.empty() || path.back() == '/') path += "index.html";
        const auto asset = FindEmbeddedAsset(path);
        if (!asset) throw NotFoundError("no such page: " + raw.path);
        response.set_header("Cache-Control", "no-cache");
        response.set_content(std::string(asset->bytes), std::string(MimeTypeForPath(path)).c_str());
      });
    };
  };
  impl_->server.Get(url_prefix + "(.*)", serve(asset_dir));
  if (!impl_->common_served) {
    impl_->server.Get("/common/(.*)", serve("common/"));
    impl_->static_prefixes.push_back("/common/");
    impl_->common_served = true;
  }
  if (!redirect_root_set_) {
    impl_->server.Get(
        "/", [url_prefix](const httplib::Request&, httplib::Response& response) { response.set_redirect(url_prefix); });
    impl_->server.Get("/favicon.ico",
                      [](const httplib::Request&, httplib::Response& response) { response.status = 204; });
    redirect_root_set_ = true;
  }
}

void WebServer::AddJsonGet(const std::string& pattern, JsonGetHandler handler) {
  impl_->server.Get(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      response.set_content(DumpJson(handler(ToHttpRequest(raw))), "application/json");
    });
  });
}

void WebServer::AddJsonPost(const std::string& pattern, JsonBodyHandler handler) {
  impl_->server.Post(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      const HttpRequest request = ToHttpRequest(raw);
      response.set_content(DumpJson(handler(request, ParseJsonBody(request.body))), "application/json");
    });
  });
}

void WebServer::AddJsonPut(const std::string& pattern, JsonBodyHandler handler) {
  impl_->server.Put(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      const HttpRequest request = ToHttpRequest(raw);
      response.set_content(DumpJson(handler(request, ParseJsonBody(request.body))), "application/json");
    });
  });
}

void WebServer::AddBinaryGet(const std::string& pattern, BinaryGetHandler handler) {
  impl_->server.Get(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      BinaryBody body = handler(ToHttpRequest(raw));
      response.set_header("Cache-Control", "no-cache");
      response.set_content(std::move(body.bytes), body.content_type.c_str());
    });
  });
}

int WebServer::Bind() {
  MVTRACK_CHECK_MSG(port_ < 0, "WebServer::Bind called twice");
  auto& server = impl_->server;
  if (options_.port == 0) {
    port_ = server.bind_to_any_port(options_.host);
  } else {
    port_ = server.bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ < 0)
    throw FileError(fmt::format("web server: cannot listen on {}:{} (in use, or not a local address)",
                                options_.host, options_.port));
  impl_->access = std::make_unique<WebAccessPolicy>(options_.host, port_, token_);
  for (const std::string& prefix : impl_->static_prefixes) impl_->access->AddStaticPrefix(prefix);
  return port_;
}

std::string WebServer::OwnerUrl(const std::string& path) const {
  MVTRACK_CHECK_MSG(port_ > 0, "OwnerUrl before Bind()");
  return Url(path) + "?token=" + token_;
}

std::string WebServer::CookieHeader() const {
  MVTRACK_CHECK_MSG(impl_->access != nullptr, "CookieHeader before Bind()");
  return impl_->access->CookieHeader();
}

std::string WebServer::Url(const std::string& path) const {
  const bool ipv6 = options_.host.find(':') != std::string::npos;
  return fmt::format("http://{}:{}{}", ipv6 ? "[" + options_.host + "]" : options_.host, port_, path);
}

void WebServer::Run(bool stop_on_signals) {
  if (port_ < 0) Bind();
  struct sigaction previous_int {}, previous_term {};
  if (stop_on_signals) {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int);
    sigaction(SIGTERM, &action, &previous_term);
  }
  // httplib's stop() only acts once the server is listening, so a watcher repeats it until
  // listen_after_bind() has returned.
  std::atomic<bool> listening_done{false};
  std::thread watcher([&] {
    while (!listening_done) {
      if (impl_->stop_requested || (stop_on_signals && g_stop_signal != 0)) impl_->server.stop();
      std::this_thread::sleep_for(kStopPollInterval);
    }
  });
  const bool ok = impl_->server.listen_after_bind();
  listening_done = true;
  watcher.join();
  if (stop_on_signals) {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
    if (g_stop_signal != 0) MVTRACK_LOG_INFO("web server: stopped by signal {}", static_cast<int>(g_stop_signal));
  }
  if (!ok && !impl_->stop_requested && g_stop_signal == 0)
    throw FileError(fmt::format("web server: listening on {} failed", Url("/")));
}

void WebServer::Stop() {
  impl_->stop_requested = true;
  impl_->server.stop();
}

}  // namespace mvtrack
