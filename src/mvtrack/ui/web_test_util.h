#pragma once
// Helpers of the web server tests: the headers of the server's owner (its access cookie and
// its Origin), and raw HTTP over a socket for what httplib's client will not send (no Host,
// two Host headers, a body that is itself a request). Include after Eigen (httplib.h).

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "mvtrack/ui/web_server.h"

namespace mvtrack::test {

// What the owner's browser sends: the access cookie and the server's own Origin.
inline httplib::Headers OwnerHeaders(const WebServer& server) {
  return {{"Cookie", server.CookieHeader()}, {"Origin", server.Url("")}};
}

// Sends the `parts` of a request as they are to 127.0.0.1:`port`, 200 ms apart (so each
// arrives by itself), and returns every byte the server answers until it closes the
// connection or stays silent for `silence_s` (without "Connection: close" it stays open).
inline std::string RawHttp(int port, const std::vector<std::string>& parts, int silence_s = 1) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
  std::string answer;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) {
    timeval timeout{silence_s, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
    for (size_t i = 0; i < parts.size(); ++i) {
      if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      for (size_t sent = 0; sent < parts[i].size();) {
        const ssize_t n = ::send(fd, parts[i].data() + sent, parts[i].size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break;
        sent += static_cast<size_t>(n);
      }
    }
    char buffer[4096];
    for (ssize_t n; (n = ::recv(fd, buffer, sizeof(buffer), 0)) > 0;) answer.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return answer;
}
inline std::string RawHttp(int port, const std::string& request) {
  return RawHttp(port, std::vector<std::string>{request});
}

// The status of the first response in a raw answer ("HTTP/1.1 403 Forbidden" → 403), else -1.
inline int RawStatus(const std::string& answer) {
  if (answer.rfind("HTTP/1.", 0) != 0 || answer.size() < 12) return -1;
  return std::stoi(answer.substr(9, 3));
}

// How many responses a raw answer holds (status lines "HTTP/1.x NNN ").
inline int RawResponseCount(const std::string& answer) {
  int count = 0;
  for (size_t at = answer.find("HTTP/1."); at != std::string::npos; at = answer.find("HTTP/1.", at + 1))
    if (at + 12 < answer.size() && answer[at + 8] == ' ' && std::isdigit(static_cast<unsigned char>(answer[at + 9])) &&
        answer[at + 12] == ' ')
      ++count;
  return count;
}

// Whether this machine can bind a socket to ::1.
inline bool HasIpv6Loopback() {
  const int fd = ::socket(AF_INET6, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in6 address{};
  address.sin6_family = AF_INET6;
  address.sin6_addr = in6addr_loopback;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  ::close(fd);
  return ok;
}

// Whether any header of `response` is a CORS header (Access-Control-*).
inline bool HasCorsHeader(const httplib::Response& response) {
  for (const auto& [name, value] : response.headers) {
    std::string lower = name;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.rfind("access-control-", 0) == 0) return true;
  }
  return false;
}

}  // namespace mvtrack::test
