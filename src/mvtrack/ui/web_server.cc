#include "mvtrack/ui/web_server.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <exception>
#include <thread>

#include <httplib.h>

#include "mvtrack/ui/embedded_assets.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

// Set by the signal handler, read by Run()'s watcher; a plain flag is all a handler may touch.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

constexpr auto kStopPollInterval = std::chrono::milliseconds(50);

void SetJsonError(httplib::Response& response, int status, const std::string& message) {
  response.status = status;
  response.set_content(Json{{"error", message}}.dump(), "application/json");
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
    MVTRACK_LOG_ERROR("web server: {} {}: internal error: {}", raw.method, raw.path, e.what());
    SetJsonError(response, 500, std::string("internal error (please report): ") + e.what());
  }
}

Json ParseJsonBody(const std::string& body) {
  try {
    return Json::parse(body);
  } catch (const Json::parse_error& e) {
    throw InputError(std::string("request body is not valid JSON: ") + e.what());
  }
}

}  // namespace

void WebServerOptions::Check() const {
  MVTRACK_CHECK_OPTION(!host.empty(), "web server: host must not be empty");
  MVTRACK_CHECK_OPTION(port >= 0 && port <= 65535, "web server: port must be in 0..65535, got {}", port);
  MVTRACK_CHECK_OPTION(max_body_bytes > 0, "web server: max_body_bytes must be positive, got {}", max_body_bytes);
  MVTRACK_CHECK_OPTION(num_threads > 0, "web server: num_threads must be positive, got {}", num_threads);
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
};

WebServer::WebServer(const WebServerOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  auto& server = impl_->server;
  const int num_threads = options_.num_threads;
  server.new_task_queue = [num_threads] { return new httplib::ThreadPool(num_threads); };
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind the same port
  // silently; SO_REUSEADDR alone keeps restarts quick and a taken port an error.
  server.set_socket_options([](socket_t socket) {
    int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server.set_payload_max_length(static_cast<size_t>(options_.max_body_bytes));
  // Error statuses that no handler filled (unknown routes, 413 from httplib) get a JSON body.
  server.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& response) {
    if (!response.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const std::string message = response.status == 404   ? "not found"
                                : response.status == 413 ? "request body too large"
                                                         : "request failed";
    SetJsonError(response, response.status, message);
    return httplib::Server::HandlerResponse::Handled;
  }));
  server.set_exception_handler([](const httplib::Request& raw, httplib::Response& response, std::exception_ptr) {
    MVTRACK_LOG_ERROR("web server: {} {}: unhandled exception", raw.method, raw.path);
    SetJsonError(response, 500, "internal error (please report)");
  });
  server.set_logger([](const httplib::Request& raw, const httplib::Response& response) {
    MVTRACK_LOG_DEBUG("web server: {} {} -> {}", raw.method, raw.path, response.status);
  });
}

WebServer::~WebServer() { Stop(); }

void WebServer::ServeAssets(const std::string& url_prefix, const std::string& asset_dir) {
  MVTRACK_CHECK(!url_prefix.empty() && url_prefix.front() == '/' && url_prefix.back() == '/');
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
    impl_->common_served = true;
  }
  if (!redirect_root_set_) {
    impl_->server.Get("/", [url_prefix](const httplib::Request&, httplib::Response& response) {
      response.set_redirect(url_prefix);
    });
    impl_->server.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& response) { response.status = 204; });
    redirect_root_set_ = true;
  }
}

void WebServer::AddJsonGet(const std::string& pattern, JsonGetHandler handler) {
  impl_->server.Get(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      response.set_content(handler(ToHttpRequest(raw)).dump(), "application/json");
    });
  });
}

void WebServer::AddJsonPost(const std::string& pattern, JsonBodyHandler handler) {
  impl_->server.Post(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      const HttpRequest request = ToHttpRequest(raw);
      response.set_content(handler(request, ParseJsonBody(request.body)).dump(), "application/json");
    });
  });
}

void WebServer::AddJsonPut(const std::string& pattern, JsonBodyHandler handler) {
  impl_->server.Put(pattern, [handler = std::move(handler)](const httplib::Request& raw, httplib::Response& response) {
    Guarded(raw, response, [&] {
      const HttpRequest request = ToHttpRequest(raw);
      response.set_content(handler(request, ParseJsonBody(request.body)).dump(), "application/json");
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
  return port_;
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
