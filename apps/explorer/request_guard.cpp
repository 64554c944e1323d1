#include "apps/explorer/request_guard.h"

#include <fmt/format.h>

#include <cctype>
#include <string>

namespace lyapkit::explorer {

namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Whether `header` (a Host header, any case) names a local host, bare or with `port`; an IPv6
// address is written in brackets there ([::1]).
bool is_local_name(const std::string& header, int port) {
  std::string host = lower(header);
  const std::string suffix = fmt::format(":{}", port);
  if (host.size() > suffix.size() &&
      host.compare(host.size() - suffix.size(), suffix.size(), suffix) == 0)
    host.resize(host.size() - suffix.size());
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') return host == "[::1]";
  return host != "::1" && is_local_host(host);
}

}  // namespace

bool is_local_host(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1";
}

std::optional<ApiError> refusal(const httplib::Request& req, int port, bool allow_remote) {
  const std::string host = req.get_header_value("Host");
  if (!allow_remote && host.empty())
    return ApiError{403, fmt::format("{} {}: no Host header; this server answers requests for "
                                     "localhost, 127.0.0.1 or [::1] (port {})",
                                     req.method, req.path, port)};
  if (!allow_remote && !is_local_name(host, port))
    return ApiError{403, fmt::format("Host '{}' is not a local name of this server (localhost, "
                                     "127.0.0.1 or [::1], port {}); serve --allow-remote "
                                     "answers any Host",
                                     host, port)};
  const std::string site = lower(req.get_header_value("Sec-Fetch-Site"));  // any case
  if (req.path.rfind("/api/", 0) == 0 && (site == "cross-site" || site == "same-site"))
    return ApiError{403, fmt::format("{}: Sec-Fetch-Site: {}: the API answers its own page, not "
                                     "a page of another origin",
                                     req.path, site)};
  if (req.method != "GET" && req.method != "HEAD")
    return ApiError{405, fmt::format("{} {}: the server takes GET (and HEAD) requests only",
                                     req.method, req.path)};
  const std::string length = req.get_header_value("Content-Length");
  const std::string body = req.has_header("Transfer-Encoding")
                               ? "Transfer-Encoding: " + req.get_header_value("Transfer-Encoding")
                           : !length.empty() && length != "0" ? "Content-Length: " + length
                                                              : "";
  if (!body.empty())
    return ApiError{413, fmt::format("{} {}: the server takes no request body ({})", req.method,
                                     req.path, body)};
  return std::nullopt;
}

}  // namespace lyapkit::explorer
