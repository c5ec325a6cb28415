// The access policy of the local web servers on its own, request by request (web_access.h);
// web_server_test.cc checks the same through real sockets.

#include "mvtrack/ui/web_access.h"

#include <gtest/gtest.h>

#include <set>

namespace mvtrack {
namespace {

constexpr int kPort = 43117;

class WebAccessPolicyTest : public ::testing::Test {
 protected:
  WebAccessPolicyTest() : token_(NewAccessToken()), policy_("127.0.0.1", kPort, token_) {
    policy_.AddStaticPrefix("/view/");
    policy_.AddStaticPrefix("/common/");
  }
  // A request of the owner's browser: right Host, the cookie, same-origin.
  AccessRequest Owner(const std::string& method, const std::string& path) const {
    AccessRequest request;
    request.method = method;
    request.path = path;
    request.host = "127.0.0.1:" + std::to_string(kPort);
    request.cookie = "mvtrack_token_" + std::to_string(kPort) + "=" + token_;
    request.sec_fetch_site = "same-origin";
    if (method == "POST" || method == "PUT" || method == "DELETE")
      request.origin = "http://127.0.0.1:" + std::to_string(kPort);
    return request;
  }

  std::string token_;
  WebAccessPolicy policy_;
};

TEST(AccessToken, Has256RandomBitsAsHex) {
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) {
    const std::string token = NewAccessToken();
    ASSERT_EQ(token.size(), 64u);
    EXPECT_EQ(token.find_first_not_of("0123456789abcdef"), std::string::npos) << token;
    seen.insert(token);
  }
  EXPECT_EQ(seen.size(), 100u);
}

TEST(AccessToken, ConstantTimeEqualsComparesEveryByte) {
  const std::string token = NewAccessToken();
  EXPECT_TRUE(ConstantTimeEquals(token, token));
  for (const size_t at : {size_t{0}, size_t{31}, size_t{63}}) {
    std::string other = token;
    other[at] = other[at] == 'a' ? 'b' : 'a';
    EXPECT_FALSE(ConstantTimeEquals(token, other)) << at;
  }
  EXPECT_FALSE(ConstantTimeEquals(token, token.substr(0, 63)));
  EXPECT_FALSE(ConstantTimeEquals(token, token + "0"));
  EXPECT_FALSE(ConstantTimeEquals(token, ""));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
}

TEST(AccessToken, LoopbackHosts) {
  for (const char* host : {"127.0.0.1", "127.1.2.3", "localhost", "LocalHost", "::1"})
    EXPECT_TRUE(IsLoopbackHost(host)) << host;
  for (const char* host : {"0.0.0.0", "192.168.1.10", "128.0.0.1", "::", "", "localhost.evil.example", "127.0.0.1.evil",
                           "[::1]", "127.0.0.1:80", "10.0.0.1"})
    EXPECT_FALSE(IsLoopbackHost(host)) << host;
}

TEST(AccessToken, CookieValuesFindsEveryValueOfTheName) {
  EXPECT_EQ(CookieValues("a=1; mvtrack_token_5=xyz;b=2", "mvtrack_token_5"), (std::vector<std::string_view>{"xyz"}));
  EXPECT_EQ(CookieValues("mvtrack_token_5=old;  mvtrack_token_5 = new ", "mvtrack_token_5"),
            (std::vector<std::string_view>{"old", "new"}));
  EXPECT_TRUE(CookieValues("mvtrack_token_50=xyz; mvtrack_token_=1; junk", "mvtrack_token_5").empty());
  EXPECT_TRUE(CookieValues("", "mvtrack_token_5").empty());
  EXPECT_EQ(CookieValues("mvtrack_token_5=", "mvtrack_token_5"), (std::vector<std::string_view>{""}));
}

TEST(WebAccessPolicy, AcceptsTheBoundAddressAndLocalhostOnly) {
  const WebAccessPolicy v4("127.0.0.1", 8080, "t");
  EXPECT_EQ(v4.allowed_hosts(), (std::vector<std::string>{"127.0.0.1:8080", "localhost:8080"}));
  const WebAccessPolicy v6("::1", 8080, "t");
  EXPECT_EQ(v6.allowed_hosts(), (std::vector<std::string>{"[::1]:8080", "localhost:8080"}));
  const WebAccessPolicy name("localhost", 8080, "t");
  EXPECT_EQ(name.allowed_hosts(), (std::vector<std::string>{"localhost:8080", "127.0.0.1:8080", "[::1]:8080"}));
  const WebAccessPolicy http("127.0.0.1", 80, "t");
  EXPECT_EQ(http.allowed_hosts(), (std::vector<std::string>{"127.0.0.1:80", "127.0.0.1", "localhost:80", "localhost"}));
  EXPECT_EQ(v4.cookie_name(), "mvtrack_token_8080");
  EXPECT_EQ(v4.CookieHeader(), "mvtrack_token_8080=t");
}

TEST_F(WebAccessPolicyTest, TheOwnersRequestsAreServed) {
  for (const char* method : {"GET", "HEAD", "POST", "PUT", "DELETE"}) {
    const AccessDecision decision = policy_.Decide(Owner(method, "/api/session"));
    EXPECT_TRUE(decision.allowed()) << method << ": " << decision.reason;
  }
  AccessRequest request = Owner("GET", "/api/frames");
  request.host = "LOCALHOST:" + std::to_string(kPort);
  EXPECT_TRUE(policy_.Decide(request).allowed());
  request.sec_fetch_site = "none";  // typed into the address bar
  EXPECT_TRUE(policy_.Decide(request).allowed());
  request.sec_fetch_site.reset();  // not a browser
  EXPECT_TRUE(policy_.Decide(request).allowed());
}

TEST_F(WebAccessPolicyTest, AForeignOrMissingHostIs403EvenForPages) {
  for (const std::string& host :
       std::vector<std::string>{"evil.example:" + std::to_string(kPort), "127.0.0.1:1", "127.0.0.1",
                                "127.0.0.2:" + std::to_string(kPort), "[::1]:" + std::to_string(kPort), ""}) {
    for (const char* path : {"/api/session", "/view/", "/"}) {
      AccessRequest request = Owner("GET", path);
      request.host = host;
      const AccessDecision decision = policy_.Decide(request);
      EXPECT_EQ(decision.status, 403) << host << " " << path;
      EXPECT_NE(decision.reason.find("not this server"), std::string::npos) << decision.reason;
    }
  }
  AccessRequest request = Owner("GET", "/view/");
  request.host.reset();
  EXPECT_EQ(policy_.Decide(request).status, 403);
  EXPECT_EQ(policy_.Decide(request).reason, "missing (or repeated) Host header");
}

TEST_F(WebAccessPolicyTest, OtherMethodsAre405) {
  for (const char* method : {"OPTIONS", "PATCH", "TRACE", "CONNECT", "get", ""}) {
    EXPECT_EQ(policy_.Decide(Owner(method, "/api/session")).status, 405) << method;
    EXPECT_EQ(policy_.Decide(Owner(method, "/view/")).status, 405) << method;
  }
}

TEST_F(WebAccessPolicyTest, EverythingButStaticPagesNeedsTheCookie) {
  for (const char* path : {"/api/session", "/api/frames", "/api/image/a/1.jpg", "/nothing", "/viewx", "/view", ""}) {
    AccessRequest request = Owner("GET", path);
    request.cookie.reset();
    EXPECT_EQ(policy_.Decide(request).status, 403) << path;
    request.cookie = "mvtrack_token_" + std::to_string(kPort) + "=" + NewAccessToken();  // another run's token
    EXPECT_EQ(policy_.Decide(request).status, 403) << path;
    request.cookie = "mvtrack_token_1=" + token_;  // the right token under another server's name
    EXPECT_EQ(policy_.Decide(request).status, 403) << path;
    request.cookie = "mvtrack_token_" + std::to_string(kPort) + "=" + token_.substr(1);
    EXPECT_EQ(policy_.Decide(request).status, 403) << path;
  }
  // A value planted beside the real one does not hide it.
  AccessRequest request = Owner("GET", "/api/session");
  request.cookie = "mvtrack_token_" + std::to_string(kPort) + "=planted; other=1; " + *request.cookie;
  EXPECT_TRUE(policy_.Decide(request).allowed());
  // Static pages: no token needed, but still only on GET/HEAD.
  for (const char* path : {"/", "/favicon.ico", "/view/", "/view/main.js", "/common/style.css", "/view/../api/x"}) {
    AccessRequest page = Owner("GET", path);
    page.cookie.reset();
    page.sec_fetch_site = "cross-site";  // a link from anywhere may open the page
    EXPECT_TRUE(policy_.Decide(page).allowed()) << path;
  }
  AccessRequest post = Owner("POST", "/view/");
  post.cookie.reset();
  EXPECT_EQ(policy_.Decide(post).status, 403);
}

TEST_F(WebAccessPolicyTest, TheTokenInThePageUrlSetsTheCookie) {
  AccessRequest request = Owner("GET", "/view/");
  request.cookie.reset();
  request.token_query = token_;
  AccessDecision decision = policy_.Decide(request);
  EXPECT_EQ(decision.status, 303);
  EXPECT_EQ(decision.location, "/view/");
  EXPECT_EQ(decision.set_cookie,
            "mvtrack_token_" + std::to_string(kPort) + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict");
  request.path = "/view/\r\nSet-Cookie: x=1";  // odd bytes are never echoed into Location
  EXPECT_EQ(policy_.Decide(request).location, "/");
  for (const std::string& wrong : std::vector<std::string>{NewAccessToken(), std::string(), token_.substr(0, 32)}) {
    request.token_query = wrong;
    decision = policy_.Decide(request);
    EXPECT_EQ(decision.status, 403);
    EXPECT_TRUE(decision.set_cookie.empty());
  }
  // On an API route the query token counts for nothing: only the cookie does.
  request = Owner("GET", "/api/session");
  request.cookie.reset();
  request.token_query = token_;
  EXPECT_EQ(policy_.Decide(request).status, 403);
}

TEST_F(WebAccessPolicyTest, RequestsFromOtherSitesAre403EvenWithTheCookie) {
  for (const char* site : {"same-site", "cross-site", "", "SAME-ORIGIN"}) {
    AccessRequest request = Owner("GET", "/api/session");
    request.sec_fetch_site = site;
    const AccessDecision decision = policy_.Decide(request);
    EXPECT_EQ(decision.status, 403) << site;
    EXPECT_NE(decision.reason.find("another site"), std::string::npos) << decision.reason;
  }
}

TEST_F(WebAccessPolicyTest, WritesNeedTheServersOwnOrigin) {
  const std::string port = std::to_string(kPort);
  for (const char* method : {"POST", "PUT", "DELETE"}) {
    for (const std::string& origin :
         std::vector<std::string>{"http://evil.example", "http://127.0.0.1:1", "http://localhost:" + port,
                                  "https://127.0.0.1:" + port, "null", "", "http://127.0.0.1:" + port + "/"}) {
      AccessRequest request = Owner(method, "/api/save");
      request.origin = origin;
      EXPECT_EQ(policy_.Decide(request).status, 403) << method << " " << origin;
    }
    AccessRequest request = Owner(method, "/api/save");
    request.origin.reset();
    EXPECT_EQ(policy_.Decide(request).status, 403) << method;
    // Through localhost the page's origin is http://localhost:PORT.
    request.host = "localhost:" + port;
    request.origin = "http://localhost:" + port;
    EXPECT_TRUE(policy_.Decide(request).allowed()) << method;
  }
  // GETs do not need an Origin, but one that is sent must be the own one.
  AccessRequest get = Owner("GET", "/api/session");
  EXPECT_FALSE(get.origin.has_value());
  EXPECT_TRUE(policy_.Decide(get).allowed());
  get.origin = "http://127.0.0.1:" + port;
  EXPECT_TRUE(policy_.Decide(get).allowed());
  get.origin = "http://evil.example";
  EXPECT_EQ(policy_.Decide(get).status, 403);
}

}  // namespace
}  // namespace mvtrack
