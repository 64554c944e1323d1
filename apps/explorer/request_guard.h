// Which requests the explorer's server takes (issue 22), decided from the request line and the
// headers alone, before any body is read and before any handler runs.
#pragma once

#include <httplib.h>

#include <optional>
#include <string>

#include "apps/explorer/api.h"

namespace lyapkit::explorer {

// The names of this machine's loopback interface: localhost, 127.0.0.1, ::1 (as `serve --host`
// takes them; a Host header writes the last [::1]).
bool is_local_host(const std::string& host);

// The refusal of `req` by a server on `port`, or nullopt to serve it:
//  - 403 when `Host` is not one of this machine's local names (is_local_host; [::1] in brackets),
//    bare or with `port`, unless `allow_remote`: a page elsewhere that reaches 127.0.0.1 by DNS
//    rebinding sends its own name;
//  - 403 for /api/ when `Sec-Fetch-Site` says a page of another origin sent it (cross-site,
//    same-site): the page's own requests are same-origin, a typed address or a tool "none";
//  - 405 for a method other than GET and HEAD;
//  - 413 for a body (a Content-Length other than 0, or a Transfer-Encoding): the API takes
//    none, and cpp-httplib 0.11 would read one into memory, chunked without any bound.
std::optional<ApiError> refusal(const httplib::Request& req, int port, bool allow_remote);

}  // namespace lyapkit::explorer
