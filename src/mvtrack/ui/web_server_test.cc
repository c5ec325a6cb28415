#include "mvtrack/ui/web_server.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include "mvtrack/ui/json_util.h"
#include "mvtrack/ui/web_access.h"
#include "mvtrack/util/logging.h"

// After Eigen (through json_util.h): httplib's system headers define macros Eigen's
// product kernels trip over when they come first.
#include "mvtrack/ui/web_test_util.h"

namespace mvtrack {
namespace {

// A server with a few routes, running on a free port in a background thread.
class WebServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WebServerOptions options;
    options.max_body_bytes = 1000;
    server_ = std::make_unique<WebServer>(options);
    server_->ServeAssets("/annotate/", "annotate/");
    server_->AddJsonGet("/api/echo", [](const HttpRequest& request) {
      const std::string* name = request.Query("name");
      if (name == nullptr) throw InputError("name: missing");
      if (*name == "ghost") throw NotFoundError("no ghost");
      if (*name == "bug") throw std::logic_error("a bug");
      return Json{{"name", *name}};
    });
    server_->AddJsonPost(R"(/api/sum/(\w+))", [this](const HttpRequest& request, const Json& body) {
      ++sum_calls_;
      return Json{{"label", request.matches.at(1)}, {"sum", JsonNumber(body, "a") + JsonNumber(body, "b")}};
    });
    server_->AddBinaryGet("/api/blob", [](const HttpRequest&) { return BinaryBody{"image/png", std::string("\x89PNG", 4)}; });
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Run(/*stop_on_signals=*/false); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_default_headers(test::OwnerHeaders(*server_));  // the owner, unless a test says otherwise
    stranger_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }
  std::string HostLine() const { return "Host: 127.0.0.1:" + std::to_string(port_) + "\r\n"; }
  std::string CookieLine() const { return "Cookie: " + server_->CookieHeader() + "\r\n"; }
  std::string OriginLine() const { return "Origin: http://127.0.0.1:" + std::to_string(port_) + "\r\n"; }
  void TearDown() override { StopServer(); }
  void StopServer() {
    if (!thread_.joinable()) return;
    server_->Stop();
    thread_.join();
  }

  std::unique_ptr<WebServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;    // sends the owner's cookie and Origin
  std::unique_ptr<httplib::Client> stranger_;  // sends neither
  std::atomic<int> sum_calls_{0};
};

TEST_F(WebServerTest, BindsLoopbackOnAFreePortAndPrintsItsUrl) {
  EXPECT_GT(port_, 0);
  EXPECT_EQ(server_->Url("/annotate/"), "http://127.0.0.1:" + std::to_string(port_) + "/annotate/");
  EXPECT_EQ(server_->OwnerUrl("/annotate/"),
            "http://127.0.0.1:" + std::to_string(port_) + "/annotate/?token=" + server_->token());
  EXPECT_EQ(server_->token().size(), 64u);
  EXPECT_EQ(server_->CookieHeader(), "mvtrack_token_" + std::to_string(port_) + "=" + server_->token());
  EXPECT_NE(WebServer(WebServerOptions{}).token(), server_->token());  // per run
}

TEST_F(WebServerTest, ServesEmbeddedAssetsAndRedirectsRoot) {
  auto style = client_->Get("/common/style.css");
  ASSERT_TRUE(style);
  EXPECT_EQ(style->status, 200);
  EXPECT_EQ(style->get_header_value("Content-Type").rfind("text/css", 0), 0u);
  EXPECT_NE(style->body.find(":root"), std::string::npos);
  auto root = client_->Get("/");
  ASSERT_TRUE(root);
  EXPECT_EQ(root->status, 302);
  EXPECT_EQ(root->get_header_value("Location"), "/annotate/");
  auto missing = client_->Get("/common/nothing.js");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(Json::parse(missing->body).at("error"), "no such page: /common/nothing.js");
}

TEST_F(WebServerTest, MapsErrorsToStatusCodesAndKeepsServing) {
  auto ok = client_->Get("/api/echo?name=cup");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(Json::parse(ok->body).at("name"), "cup");
  EXPECT_EQ(client_->Get("/api/echo")->status, 400);
  EXPECT_EQ(client_->Get("/api/echo?name=ghost")->status, 404);
  auto bug = client_->Get("/api/echo?name=bug");
  EXPECT_EQ(bug->status, 500);
  EXPECT_NE(Json::parse(bug->body).at("error").get<std::string>().find("a bug"), std::string::npos);
  auto unknown = client_->Get("/api/nothing");
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(Json::parse(unknown->body).at("error"), "not found");
  EXPECT_EQ(client_->Get("/api/echo?name=again")->status, 200);  // still alive
}

TEST_F(WebServerTest, RequestBytesThatAreNotUtf8AreQuotedNotFatal) {
  // The handler echoes the decoded query; the refusal quotes the Host header.
  auto echo = client_->Get("/api/echo?name=cup%FF%FE");
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->status, 200);
  EXPECT_EQ(Json::parse(echo->body).at("name"), "cup\xEF\xBF\xBD\xEF\xBF\xBD");  // U+FFFD twice
  const std::string refused = test::RawHttp(
      port_, "GET /api/echo?name=cup HTTP/1.1\r\nHost: \xFF\xFE:1\r\n" + CookieLine() + "Connection: close\r\n\r\n");
  EXPECT_EQ(test::RawStatus(refused), 403) << refused;
  auto body = client_->Post("/api/sum/x", "{\"a\": \"\xFF\"}", "application/json");
  EXPECT_EQ(body->status, 400);
  EXPECT_NE(Json::parse(body->body).at("error").get<std::string>().find("not valid JSON"), std::string::npos);
}

TEST_F(WebServerTest, ValidatesJsonBodies) {
  auto sum = client_->Post("/api/sum/x", R"({"a": 1.5, "b": 2})", "application/json");
  ASSERT_TRUE(sum);
  EXPECT_EQ(sum->status, 200);
  EXPECT_DOUBLE_EQ(Json::parse(sum->body).at("sum").get<double>(), 3.5);
  EXPECT_EQ(Json::parse(sum->body).at("label"), "x");

  auto bad_json = client_->Post("/api/sum/x", "{a: 1", "application/json");
  EXPECT_EQ(bad_json->status, 400);
  EXPECT_NE(bad_json->body.find("not valid JSON"), std::string::npos);
  auto wrong_type = client_->Post("/api/sum/x", R"({"a": "1", "b": 2})", "application/json");
  EXPECT_EQ(wrong_type->status, 400);
  EXPECT_EQ(Json::parse(wrong_type->body).at("error"), "a: expected a finite number");
  auto not_object = client_->Post("/api/sum/x", "[1, 2]", "application/json");
  EXPECT_EQ(not_object->status, 400);
  auto overflow = client_->Post("/api/sum/x", R"({"a": 1e400, "b": 2})", "application/json");
  EXPECT_EQ(overflow->status, 400);  // not a 500
}

TEST_F(WebServerTest, RefusesOversizedBodies) {
  const std::string big = R"({"a": 1, "b": 2, "pad": ")" + std::string(2000, 'x') + "\"}";
  auto response = client_->Post("/api/sum/x", big, "application/json");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 413);
  EXPECT_EQ(client_->Get("/api/echo?name=after")->status, 200);
}

TEST_F(WebServerTest, ServesBinaryBodies) {
  auto blob = client_->Get("/api/blob");
  ASSERT_TRUE(blob);
  EXPECT_EQ(blob->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(blob->body, std::string("\x89PNG", 4));
}

TEST_F(WebServerTest, AForeignMissingOrRepeatedHostIs403) {
  const std::string port = std::to_string(port_);
  const auto get = [&](const std::string& path, const std::string& host_lines) {
    return test::RawHttp(port_,
                         "GET " + path + " HTTP/1.1\r\n" + host_lines + CookieLine() + "Connection: close\r\n\r\n");
  };
  for (const std::string& path : std::vector<std::string>{"/api/echo?name=cup", "/annotate/", "/"}) {
    for (const std::string& host : std::vector<std::string>{"evil.example:" + port, "127.0.0.1:1", "127.0.0.1",
                                                            "127.0.0.2:" + port, "[::1]:" + port}) {
      const std::string answer = get(path, "Host: " + host + "\r\n");
      EXPECT_EQ(test::RawStatus(answer), 403) << path << " Host " << host;
      EXPECT_NE(answer.find("is not this server"), std::string::npos) << answer;
    }
    EXPECT_EQ(test::RawStatus(get(path, "")), 403) << path << " without Host";
    EXPECT_EQ(test::RawStatus(get(path, HostLine() + "Host: evil.example\r\n")), 403) << path << " two Hosts";
    EXPECT_EQ(test::RawStatus(test::RawHttp(port_, "GET " + path + " HTTP/1.0\r\n\r\n")), 403) << path;
  }
  EXPECT_EQ(test::RawStatus(get("/api/echo?name=cup", HostLine())), 200);
  EXPECT_EQ(test::RawStatus(get("/api/echo?name=cup", "Host: localhost:" + port + "\r\n")), 200);
  // httplib's client with a Host header of its own: refused too.
  auto rebound = client_->Get("/api/echo?name=cup", {{"Host", "evil.example:" + port}});
  ASSERT_TRUE(rebound);
  EXPECT_EQ(rebound->status, 403);
}

TEST_F(WebServerTest, TheApiNeedsTheTokenCookie) {
  const std::string name = "mvtrack_token_" + std::to_string(port_) + "=";
  auto none = stranger_->Get("/api/echo?name=cup");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 403);
  EXPECT_NE(Json::parse(none->body).at("error").get<std::string>().find("open the URL that mvtrack printed"),
            std::string::npos);
  std::string wrong = server_->token();
  wrong[10] = wrong[10] == '0' ? '1' : '0';
  for (const std::string& cookie :
       std::vector<std::string>{name + wrong, name + server_->token().substr(0, 63), name,
                                "mvtrack_token_1=" + server_->token(), name + server_->token() + "x"})
    EXPECT_EQ(stranger_->Get("/api/echo?name=cup", {{"Cookie", cookie}})->status, 403) << cookie;
  EXPECT_EQ(stranger_->Get("/api/blob")->status, 403);
  EXPECT_EQ(stranger_->Get("/api/nothing")->status, 403);  // unknown routes too: no probing
  EXPECT_EQ(stranger_->Get("/api/echo?name=cup&token=" + server_->token())->status, 403);  // the cookie only
  auto right = stranger_->Get("/api/echo?name=cup", {{"Cookie", "a=1; " + name + server_->token() + "; b=2"}});
  ASSERT_TRUE(right);
  EXPECT_EQ(right->status, 200);
  EXPECT_EQ(Json::parse(right->body).at("name"), "cup");
  // The static pages need no token.
  EXPECT_EQ(stranger_->Get("/annotate/")->status, 200);
  EXPECT_EQ(stranger_->Get("/common/style.css")->status, 200);
}

TEST_F(WebServerTest, TheOwnerUrlSetsAnHttpOnlyStrictCookieAndRedirects) {
  const std::string url = server_->OwnerUrl("/annotate/");
  const std::string path = url.substr(url.find("/annotate/"));
  auto login = stranger_->Get(path.c_str());
  ASSERT_TRUE(login);
  EXPECT_EQ(login->status, 303);
  EXPECT_EQ(login->get_header_value("Location"), "/annotate/");
  EXPECT_EQ(login->get_header_value("Set-Cookie"),
            "mvtrack_token_" + std::to_string(port_) + "=" + server_->token() + "; Path=/; HttpOnly; SameSite=Strict");
  EXPECT_EQ(login->get_header_value("Cache-Control"), "no-store");
  auto wrong = stranger_->Get(("/annotate/?token=" + NewAccessToken()).c_str());
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 403);
  EXPECT_FALSE(wrong->has_header("Set-Cookie"));
}

TEST_F(WebServerTest, TheLogNeverShowsAToken) {
  const LogLevel level = GetLogLevel();
  SetLogLevel(LogLevel::kDebug);  // (the first call installs the facade's logger)
  std::ostringstream log;
  spdlog::default_logger()->sinks().push_back(std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  const std::string wrong = NewAccessToken();
  EXPECT_EQ(stranger_->Get(("/annotate/?a=1&token=" + server_->token()).c_str())->status, 303);
  EXPECT_EQ(stranger_->Get(("/annotate/?token=" + wrong + "&b=2").c_str())->status, 403);
  // A request is logged after its response is sent, on its worker: only once the server has
  // stopped (its workers joined) is every line in, and the sink safe to remove.
  StopServer();
  SetLogLevel(level);
  spdlog::default_logger()->sinks().pop_back();
  const std::string text = log.str();
  EXPECT_NE(text.find("GET /annotate/?a=1&token=... -> 303"), std::string::npos) << text;
  EXPECT_NE(text.find("refused GET /annotate/?token=...&b=2 (403)"), std::string::npos) << text;
  EXPECT_EQ(text.find(server_->token()), std::string::npos);
  EXPECT_EQ(text.find(wrong), std::string::npos);
}

TEST_F(WebServerTest, WritesNeedTheServersOwnOrigin) {
  const std::string body = R"({"a": 1, "b": 2})";
  const std::string port = std::to_string(port_);
  for (const std::string& origin :
       std::vector<std::string>{"http://evil.example", "http://127.0.0.1:1", "http://localhost:" + port, "null",
                                "https://127.0.0.1:" + port}) {
    auto response = stranger_->Post("/api/sum/x", {{"Cookie", server_->CookieHeader()}, {"Origin", origin}}, body,
                                    "application/json");
    ASSERT_TRUE(response);
    EXPECT_EQ(response->status, 403) << origin;
    EXPECT_NE(Json::parse(response->body).at("error").get<std::string>().find("is not this server's"),
              std::string::npos);
  }
  auto no_origin = stranger_->Post("/api/sum/x", {{"Cookie", server_->CookieHeader()}}, body, "application/json");
  EXPECT_EQ(no_origin->status, 403);
  EXPECT_EQ(Json::parse(no_origin->body).at("error"), "POST without an Origin header");
  auto no_token = stranger_->Post("/api/sum/x", {{"Origin", server_->Url("")}}, body, "application/json");
  EXPECT_EQ(no_token->status, 403);
  EXPECT_EQ(
      stranger_->Delete("/api/sum/x", {{"Cookie", server_->CookieHeader()}, {"Origin", "http://evil.example"}})->status,
      403);
  EXPECT_EQ(sum_calls_, 0);  // no refused request reached the handler
  auto owner = client_->Post("/api/sum/x", body, "application/json");
  ASSERT_TRUE(owner);
  EXPECT_EQ(owner->status, 200);
  EXPECT_EQ(Json::parse(owner->body).at("sum"), 3.0);
  EXPECT_EQ(sum_calls_, 1);
  EXPECT_EQ(client_->Delete("/api/sum/x")->status, 404);  // allowed through, but no such route
}

TEST_F(WebServerTest, OtherSitesAreRefusedEvenWithTheCookie) {
  for (const char* site : {"same-site", "cross-site"}) {
    auto response = client_->Get("/api/echo?name=cup", {{"Sec-Fetch-Site", site}});
    ASSERT_TRUE(response);
    EXPECT_EQ(response->status, 403) << site;
  }
  EXPECT_EQ(client_->Get("/api/echo?name=cup", {{"Sec-Fetch-Site", "same-origin"}})->status, 200);
  EXPECT_EQ(client_->Get("/api/echo?name=cup", {{"Sec-Fetch-Site", "none"}})->status, 200);
}

TEST_F(WebServerTest, NoAnswerCarriesCorsHeadersAndPreflightsAre405) {
  std::vector<httplib::Result> answers;
  answers.push_back(client_->Options("/api/sum/x", {{"Access-Control-Request-Method", "POST"},
                                                    {"Access-Control-Request-Headers", "content-type"}}));
  ASSERT_TRUE(answers.back());
  EXPECT_EQ(answers.back()->status, 405);
  EXPECT_EQ(answers.back()->get_header_value("Allow"), "GET, HEAD, POST, PUT, DELETE");
  answers.push_back(client_->Get("/api/echo?name=cup", {{"Origin", "http://evil.example"}}));
  EXPECT_EQ(answers.back()->status, 403);
  answers.push_back(client_->Get("/api/echo?name=cup"));
  EXPECT_EQ(answers.back()->status, 200);
  answers.push_back(client_->Post("/api/sum/x", R"({"a": 1, "b": 2})", "application/json"));
  answers.push_back(client_->Get("/api/echo?name=ghost"));
  answers.push_back(client_->Get("/annotate/"));
  answers.push_back(client_->Get("/"));
  answers.push_back(stranger_->Get("/api/blob"));
  answers.push_back(stranger_->Get("/annotate/?token=x"));
  answers.push_back(client_->Get("/api/blob"));
  for (const auto& answer : answers) {
    ASSERT_TRUE(answer);
    EXPECT_FALSE(test::HasCorsHeader(*answer)) << answer->status;
    EXPECT_NE(answer->get_header_value("Content-Security-Policy").find("frame-ancestors 'none'"), std::string::npos);
    EXPECT_EQ(answer->get_header_value("Cross-Origin-Resource-Policy"), "same-origin");
    EXPECT_EQ(answer->get_header_value("X-Content-Type-Options"), "nosniff");
    EXPECT_EQ(answer->get_header_value("Referrer-Policy"), "no-referrer");
  }
}

TEST_F(WebServerTest, ARefusedBodyIsNeverReadAsAnotherRequest) {
  // The body of a refused POST is a complete owner's request, sent after the headers as a
  // browser may; it must not be served. (The outer request leaves the connection open.)
  const std::string inner = "POST /api/sum/x HTTP/1.1\r\n" + HostLine() + CookieLine() + OriginLine() +
                            "Connection: close\r\nContent-Type: application/json\r\nContent-Length: 16\r\n\r\n"
                            "{\"a\": 1, \"b\": 2}";
  for (const std::string& refusal : {std::string("Origin: http://evil.example\r\n"), std::string("")}) {
    const std::string outer = "POST /api/sum/x HTTP/1.1\r\n" + HostLine() + (refusal.empty() ? "" : CookieLine()) +
                              refusal + "Content-Type: text/plain\r\nContent-Length: " + std::to_string(inner.size()) +
                              "\r\n\r\n";
    for (const auto& parts : {std::vector<std::string>{outer + inner}, std::vector<std::string>{outer, inner}}) {
      const std::string answer = test::RawHttp(port_, parts);
      EXPECT_EQ(test::RawStatus(answer), 403) << parts.size();
      EXPECT_EQ(test::RawResponseCount(answer), 1) << answer;
      EXPECT_EQ(sum_calls_, 0);
    }
  }
  // The control: the same request after an allowed one is served, and seen.
  const std::string allowed = "GET /api/echo?name=cup HTTP/1.1\r\n" + HostLine() + CookieLine() + "\r\n";
  const std::string both = test::RawHttp(port_, {allowed, inner});
  EXPECT_EQ(test::RawResponseCount(both), 2) << both;
  EXPECT_EQ(sum_calls_, 1);
}

TEST(WebServer, OneThreadAndAShortQueueStillServeManyClients) {
  WebServerOptions options;
  options.num_threads = 1;
  options.max_queued_connections = 1;
  WebServer server(options);
  std::atomic<int> served{0};
  server.AddJsonGet("/api/n", [&](const HttpRequest&) { return Json{{"n", ++served}}; });
  const int port = server.Bind();
  std::thread thread([&] { server.Run(false); });
  std::atomic<int> ok{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 12; ++c)
    clients.emplace_back([&] {
      httplib::Client client("127.0.0.1", port);
      client.set_default_headers(test::OwnerHeaders(server));
      for (int i = 0; i < 10; ++i)
        if (auto r = client.Get("/api/n"); r && r->status == 200) ++ok;
    });
  for (std::thread& t : clients) t.join();
  server.Stop();
  thread.join();
  EXPECT_EQ(ok, 120);
  EXPECT_EQ(served, 120);
}

TEST(WebServer, StopBeforeRunReturnsAndOptionsAreChecked) {
  WebServer server(WebServerOptions{});
  server.Bind();
  server.Stop();
  server.Run(false);  // returns at once
  WebServerOptions bad;
  bad.port = 70000;
  EXPECT_THROW(WebServer{bad}, OptionError);
  for (const char* host : {"", "0.0.0.0", "192.168.1.10", "::", "example.org"}) {
    bad = WebServerOptions{};
    bad.host = host;
    EXPECT_THROW(WebServer{bad}, OptionError) << host;
  }
  for (const auto& [field, value] : {std::pair{&WebServerOptions::num_threads, 0},
                                     {&WebServerOptions::max_queued_connections, 0},
                                     {&WebServerOptions::idle_timeout_s, 0}, {&WebServerOptions::max_body_bytes, -1}}) {
    bad = WebServerOptions{};
    bad.*field = value;
    EXPECT_THROW(bad.Check(), OptionError);
  }
  if (!test::HasIpv6Loopback()) return;  // a container without ::1: nothing more to check
  WebServerOptions v6;
  v6.host = "::1";
  WebServer on_v6(v6);
  EXPECT_GT(on_v6.Bind(), 0);
  EXPECT_EQ(on_v6.Url("/x"), "http://[::1]:" + std::to_string(on_v6.port()) + "/x");
}

TEST(WebServer, BindingATakenPortIsAFileError) {
  WebServer first(WebServerOptions{});
  WebServerOptions options;
  options.port = first.Bind();
  WebServer second(options);
  EXPECT_THROW(second.Bind(), FileError);
}

}  // namespace
}  // namespace mvtrack
