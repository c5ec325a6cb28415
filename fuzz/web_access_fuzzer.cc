// libFuzzer harness: WebAccessPolicy, the Host / token / Origin checks every request of the
// web apps passes first. The input is up to seven lines: method, path, Host, Origin, Cookie,
// Sec-Fetch-Site, ?token= ("-" or a missing line: not sent). The token is fixed here (the seeds
// carry it) so the fuzzer reaches the allowed paths too. Decide must never throw, and whatever
// it lets through must satisfy the rules of web_access.h.
#include <algorithm>
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/ui/json_util.h"
#include "mvtrack/ui/web_access.h"
#include "mvtrack/util/error.h"

namespace {

using namespace mvtrack;

constexpr const char* kToken = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
constexpr int kPort = 8080;

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
  return text;
}

}  // namespace

void FuzzOne(const std::string& bytes) {
  static const WebAccessPolicy policy = [] {
    WebAccessPolicy p("127.0.0.1", kPort, kToken);
    p.AddStaticPrefix("/view/");
    p.AddStaticPrefix("/common/");
    return p;
  }();
  std::vector<std::optional<std::string>> fields;
  std::istringstream in(bytes);
  for (std::string line; fields.size() < 7 && std::getline(in, line);)
    fields.push_back(line == "-" ? std::nullopt : std::optional<std::string>(line));
  fields.resize(7);
  AccessRequest request;
  request.method = fields[0].value_or("GET");
  request.path = fields[1].value_or("/");
  request.host = fields[2];
  request.origin = fields[3];
  request.cookie = fields[4];
  request.sec_fetch_site = fields[5];
  request.token_query = fields[6];

  const AccessDecision decision = policy.Decide(request);
  DumpJson(Json{{"error", decision.reason}});  // the refusal's body must be writable
  MVTRACK_CHECK(decision.status == 0 || decision.status == 303 || decision.status == 403 || decision.status == 405);
  MVTRACK_CHECK(decision.allowed() == decision.reason.empty() || decision.status == 303);
  if (decision.status == 403 || decision.status == 405) return;
  // Served or redirected: the Host was this server's, the method one of five.
  const auto& hosts = policy.allowed_hosts();
  MVTRACK_CHECK(request.host && std::find(hosts.begin(), hosts.end(), Lower(*request.host)) != hosts.end());
  const bool write = request.method == "POST" || request.method == "PUT" || request.method == "DELETE";
  MVTRACK_CHECK(write || request.method == "GET" || request.method == "HEAD");
  if (decision.status == 303) {
    MVTRACK_CHECK(request.token_query == std::string(kToken));
    MVTRACK_CHECK(decision.location.find_first_of("\r\n") == std::string::npos && decision.location.front() == '/');
    return;
  }
  const bool page = !write && (request.path == "/" || request.path == "/favicon.ico" ||
                               request.path.rfind("/view/", 0) == 0 || request.path.rfind("/common/", 0) == 0);
  if (page) return;
  const std::string cookie = request.cookie.value_or("");
  const auto values = CookieValues(cookie, policy.cookie_name());  // views into `cookie`
  MVTRACK_CHECK(std::find(values.begin(), values.end(), kToken) != values.end());
  MVTRACK_CHECK(!write || (request.origin && Lower(*request.origin) == "http://" + Lower(*request.host)));
  MVTRACK_CHECK(!request.sec_fetch_site || *request.sec_fetch_site == "same-origin" || *request.sec_fetch_site == "none");
}
