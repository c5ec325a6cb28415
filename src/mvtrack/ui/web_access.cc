#include "mvtrack/ui/web_access.h"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <sys/random.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr size_t kTokenBytes = 32;  // 256 bits
constexpr const char* kCookiePrefix = "mvtrack_token_";
constexpr int kDefaultHttpPort = 80;

std::string Lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
  return out;
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

bool IsWriteMethod(const std::string& method) { return method == "POST" || method == "PUT" || method == "DELETE"; }

bool IsKnownMethod(const std::string& method) { return method == "GET" || method == "HEAD" || IsWriteMethod(method); }

// The path itself when it is plain ([A-Za-z0-9/._-], starting with '/'), else "/": the
// redirect after the token never echoes odd bytes into a header.
std::string RedirectTarget(const std::string& path) {
  const bool plain = !path.empty() && path.front() == '/' && std::all_of(path.begin(), path.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '/' || c == '.' || c == '_' || c == '-';
  });
  return plain ? path : "/";
}

AccessDecision Refuse(int status, std::string reason) { return {status, std::move(reason), "", ""}; }

}  // namespace

std::string NewAccessToken() {
  unsigned char bytes[kTokenBytes];
  size_t filled = 0;
  while (filled < kTokenBytes) {
    const ssize_t got = getrandom(bytes + filled, kTokenBytes - filled, 0);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw FileError(std::string("web server: no random bytes for the access token (getrandom: ") +
                      std::strerror(errno) + ")");
    }
    filled += static_cast<size_t>(got);
  }
  std::string hex;
  hex.reserve(2 * kTokenBytes);
  for (const unsigned char b : bytes) hex += fmt::format("{:02x}", b);
  return hex;
}

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;  // the length is no secret: tokens have one length
  unsigned char difference = 0;
  for (size_t i = 0; i < a.size(); ++i)
    difference |= static_cast<unsigned char>(static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i]));
  return difference == 0;
}

bool IsLoopbackHost(std::string_view host) {
  const std::string name = Lower(host);
  if (name == "localhost" || name == "::1") return true;
  in_addr address{};
  if (inet_pton(AF_INET, name.c_str(), &address) != 1) return false;
  return (ntohl(address.s_addr) >> 24) == 127;
}

std::vector<std::string_view> CookieValues(std::string_view header, std::string_view name) {
  std::vector<std::string_view> values;
  while (!header.empty()) {
    const size_t end = std::min(header.find(';'), header.size());
    const std::string_view pair = Trim(header.substr(0, end));
    header.remove_prefix(std::min(end + 1, header.size()));
    const size_t equals = pair.find('=');
    if (equals == std::string_view::npos) continue;
    if (Trim(pair.substr(0, equals)) == name) values.push_back(Trim(pair.substr(equals + 1)));
  }
  return values;
}

WebAccessPolicy::WebAccessPolicy(const std::string& host, int port, std::string token) : token_(std::move(token)) {
  MVTRACK_CHECK_MSG(!token_.empty(), "empty access token");
  MVTRACK_CHECK_MSG(port > 0 && port <= 65535, "port {}", port);
  cookie_name_ = kCookiePrefix + std::to_string(port);
  const std::string name = Lower(host);
  std::vector<std::string> names = {name.find(':') != std::string::npos ? "[" + name + "]" : name, "localhost"};
  if (name == "localhost") names = {"localhost", "127.0.0.1", "[::1]"};
  for (const std::string& n : names) {
    allowed_hosts_.push_back(n + ":" + std::to_string(port));
    if (port == kDefaultHttpPort) allowed_hosts_.push_back(n);  // browsers leave out :80
  }
}

void WebAccessPolicy::AddStaticPrefix(const std::string& prefix) {
  MVTRACK_CHECK(!prefix.empty() && prefix.front() == '/');
  static_prefixes_.push_back(prefix);
}

bool WebAccessPolicy::IsStaticPage(const AccessRequest& request) const {
  if (request.method != "GET" && request.method != "HEAD") return false;
  if (request.path == "/" || request.path == "/favicon.ico") return true;
  return std::any_of(static_prefixes_.begin(), static_prefixes_.end(),
                     [&](const std::string& prefix) { return request.path.rfind(prefix, 0) == 0; });
}

bool WebAccessPolicy::HasValidCookie(const std::string& cookie_header) const {
  // Every value is compared: a cookie of the same name planted by a page on another port
  // (cookies ignore ports) must not hide the real one.
  bool valid = false;
  for (const std::string_view value : CookieValues(cookie_header, cookie_name_))
    valid = ConstantTimeEquals(value, token_) || valid;
  return valid;
}

AccessDecision WebAccessPolicy::Decide(const AccessRequest& request) const {
  if (!request.host) return Refuse(403, "missing (or repeated) Host header");
  const std::string host = Lower(*request.host);
  if (std::find(allowed_hosts_.begin(), allowed_hosts_.end(), host) == allowed_hosts_.end())
    return Refuse(403, "Host '" + *request.host + "' is not this server (only " + allowed_hosts_.front() + ")");
  if (!IsKnownMethod(request.method)) return Refuse(405, "method " + request.method + " not allowed");

  if (IsStaticPage(request)) {
    if (!request.token_query) return {};
    if (!ConstantTimeEquals(*request.token_query, token_))
      return Refuse(403, "wrong token: open the URL that mvtrack printed when it started");
    return {303, "", RedirectTarget(request.path), cookie_name_ + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict"};
  }

  if (request.sec_fetch_site && *request.sec_fetch_site != "same-origin" && *request.sec_fetch_site != "none")
    return Refuse(403, "request from another site (Sec-Fetch-Site: " + *request.sec_fetch_site + ")");
  if (!request.cookie || !HasValidCookie(*request.cookie))
    return Refuse(403,
                  "no valid access token: open the URL that mvtrack printed when it started "
                  "(it carries ?token=...)");
  if (!request.origin && IsWriteMethod(request.method))
    return Refuse(403, request.method + " without an Origin header");
  if (request.origin && Lower(*request.origin) != "http://" + host)
    return Refuse(403, "Origin '" + *request.origin + "' is not this server's (http://" + host + ")");
  return {};
}

}  // namespace mvtrack
