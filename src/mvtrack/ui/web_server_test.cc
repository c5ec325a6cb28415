#include "mvtrack/ui/web_server.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "mvtrack/ui/json_util.h"
#include "mvtrack/ui/trial_file_guard.h"

// After Eigen (through json_util.h): httplib's system headers define macros Eigen's
// product kernels trip over when they come first.
#include <httplib.h>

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
    server_->AddJsonPost(R"(/api/sum/(\w+))", [](const HttpRequest& request, const Json& body) {
      return Json{{"label", request.matches.at(1)}, {"sum", JsonNumber(body, "a") + JsonNumber(body, "b")}};
    });
    server_->AddBinaryGet("/api/blob", [](const HttpRequest&) { return BinaryBody{"image/png", std::string("\x89PNG", 4)}; });
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Run(/*stop_on_signals=*/false); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }
  void TearDown() override {
    server_->Stop();
    thread_.join();
  }

  std::unique_ptr<WebServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(WebServerTest, BindsLoopbackOnAFreePortAndPrintsItsUrl) {
  EXPECT_GT(port_, 0);
  EXPECT_EQ(server_->Url("/annotate/"), "http://127.0.0.1:" + std::to_string(port_) + "/annotate/");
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

TEST(WebServer, StopBeforeRunReturnsAndOptionsAreChecked) {
  WebServer server(WebServerOptions{});
  server.Bind();
  server.Stop();
  server.Run(false);  // returns at once
  WebServerOptions bad;
  bad.port = 70000;
  EXPECT_THROW(WebServer{bad}, OptionError);
  bad = WebServerOptions{};
  bad.host.clear();
  EXPECT_THROW(WebServer{bad}, OptionError);
}

TEST(WebServer, BindingATakenPortIsAFileError) {
  WebServer first(WebServerOptions{});
  WebServerOptions options;
  options.port = first.Bind();
  WebServer second(options);
  EXPECT_THROW(second.Bind(), FileError);
}

TEST(TrialFileGuard, ResolvesOnlyFilesInsideTheTrial) {
  const auto root = std::filesystem::temp_directory_path() / "mvtrack_guard_test";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "trial" / "sub");
  std::ofstream(root / "trial" / "a.yaml") << "a";
  std::ofstream(root / "trial" / "sub" / "b.yaml") << "b";
  std::ofstream(root / "secret.txt") << "secret";
  std::filesystem::create_symlink(root / "secret.txt", root / "trial" / "escape.txt");
  std::filesystem::create_symlink(root / "trial" / "a.yaml", root / "trial" / "inside.yaml");
  const TrialFileGuard guard(root / "trial");

  EXPECT_EQ(guard.Resolve("a.yaml"), std::filesystem::canonical(root / "trial" / "a.yaml"));
  EXPECT_EQ(guard.Resolve("sub/b.yaml").filename(), "b.yaml");
  EXPECT_EQ(guard.Resolve("inside.yaml").filename(), "a.yaml");
  for (const char* bad : {"../secret.txt", "sub/../a.yaml", "./a.yaml", "/etc/passwd", "escape.txt", "sub",
                          "", "missing.yaml", "sub//b.yaml", "sub\\b.yaml"})
    EXPECT_THROW(guard.Resolve(bad), NotFoundError) << bad;
  EXPECT_THROW(TrialFileGuard(root / "secret.txt"), FileError);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace mvtrack
