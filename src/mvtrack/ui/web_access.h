#pragma once
// Who may use a local web server (web_server.h): only the person who started it. The server
// listens on loopback only (WebServerOptions::Check), and every request passes these checks
// before any handler runs (WebServer applies WebAccessPolicy::Decide to each request):
//
//  1. Host: the header must name the bound address and port: "127.0.0.1:PORT" (or the
//     127.x.y.z bound), "[::1]:PORT" when bound to ::1, and "localhost:PORT". A missing,
//     repeated or other Host is 403. This is the DNS-rebinding defence: a page of
//     evil.example whose name was re-pointed to 127.0.0.1 sends "Host: evil.example:PORT".
//  2. Methods: GET, HEAD, POST, PUT and DELETE; any other (OPTIONS preflights included) is
//     405. No response carries an Access-Control-Allow-* header: there is no CORS, so a page
//     of another origin can neither read an answer nor send a preflighted request.
//  3. Token: a per-run random token (256 bits from the kernel's CSPRNG, getrandom(2)) is in
//     the URL mvtrack prints, e.g. http://127.0.0.1:PORT/view/?token=T. Opening it sets the
//     cookie mvtrack_token_PORT=T (HttpOnly, SameSite=Strict, Path=/) and redirects (303) to
//     the page without the token. Every request other than the static pages (GET/HEAD of
//     "/", /favicon.ico and the asset prefixes, web_server.h ServeAssets) needs that cookie:
//     without it, or with another value, 403. Tokens are compared in constant time. The port
//     is part of the cookie's name because browsers keep cookies per host, not per port, so
//     `mvtrack view` and `mvtrack annotate` running side by side keep theirs apart. Scripts
//     send the header "Cookie: mvtrack_token_PORT=T" (WebAccessPolicy::CookieHeader).
//  4. Fetch metadata: a request that needs the token and carries Sec-Fetch-Site other than
//     "same-origin" or "none" is 403. A page on another port of 127.0.0.1 is the same *site*,
//     so SameSite=Strict still sends it the cookie; this check (and Cross-Origin-Resource-
//     Policy: same-origin on every answer) keeps such a page from using it.
//  5. Origin: POST, PUT and DELETE also need an Origin header equal to the server's own
//     origin, "http://" + the (checked) Host; a foreign, "null" or missing Origin is 403. On
//     the other requests that need the token, an Origin, when sent, must be the own one too.
//
// The policy is plain data in, decision out (no sockets), so tests and the fuzzer
// (fuzz/web_access_fuzzer.cc) call it directly.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mvtrack {

// The parts of a request the policy looks at. A header is nullopt when it is absent or
// given more than once.
struct AccessRequest {
  std::string method;
  std::string path;  // decoded, without the query
  std::optional<std::string> host;
  std::optional<std::string> origin;
  std::optional<std::string> cookie;
  std::optional<std::string> sec_fetch_site;
  std::optional<std::string> token_query;  // the ?token= parameter
};

struct AccessDecision {
  // 0: serve the request; 303: redirect (location, set_cookie); 403 or 405: refused.
  int status = 0;
  std::string reason;      // why it was refused (the JSON error), empty otherwise
  std::string location;    // 303 only
  std::string set_cookie;  // 303 only: the Set-Cookie header value
  bool allowed() const { return status == 0; }
};

class WebAccessPolicy {
 public:
  // `host` and `port` as bound (host a loopback address or "localhost"); `token` as made by
  // NewAccessToken(). Throws InternalError for an empty token or a port outside 1..65535.
  WebAccessPolicy(const std::string& host, int port, std::string token);

  // Static pages: GET and HEAD of paths starting with `prefix` ("/view/") need no token.
  // "/" and "/favicon.ico" are always static pages.
  void AddStaticPrefix(const std::string& prefix);

  // Never throws; refusals name their reason.
  AccessDecision Decide(const AccessRequest& request) const;

  const std::string& token() const { return token_; }
  const std::string& cookie_name() const { return cookie_name_; }
  // "mvtrack_token_PORT=TOKEN": the Cookie header a script sends.
  std::string CookieHeader() const { return cookie_name_ + "=" + token_; }
  // Host header values accepted, lower case ("127.0.0.1:8080", "localhost:8080", ...).
  const std::vector<std::string>& allowed_hosts() const { return allowed_hosts_; }

 private:
  bool IsStaticPage(const AccessRequest& request) const;
  bool HasValidCookie(const std::string& cookie_header) const;

  std::string token_;
  std::string cookie_name_;
  std::vector<std::string> allowed_hosts_;
  std::vector<std::string> static_prefixes_;
};

// 32 bytes from getrandom(2) as 64 lower-case hex digits. Throws FileError when the kernel
// gives no random bytes.
std::string NewAccessToken();

// Whether a and b are equal, in time that depends only on their lengths.
bool ConstantTimeEquals(std::string_view a, std::string_view b);

// Whether `host` is a loopback address: "localhost", "::1" or 127.x.y.z.
bool IsLoopbackHost(std::string_view host);

// Every value of cookie `name` in a Cookie header ("a=1; b=2"), in order; views into `header`,
// which must outlive them.
std::vector<std::string_view> CookieValues(std::string_view header, std::string_view name);

}  // namespace mvtrack
