// The explorer's JSON API (issue 13, README "Explorer"): GET /api/COMMAND?OPTION=VALUE&...
// runs `lyapkit COMMAND --OPTION=VALUE ... --json` and answers with that command's --json
// object. Options are the CLI's without the dashes, only those apps/explorer/offered_options.h
// lists, each passed as a value (never as option text); an empty value is a flag (`double`),
// and `set` may repeat: /api/zubov?degree=12&phi=1,0,0.05&set=Xc=0.3.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace lyapkit::explorer {

// An answer: HTTP status, content type and body (and, for a header, its file name).
struct Response {
  int status = 200;
  // With a charset parameter: cpp-httplib 0.11 brotli-compresses (quality 11) bodies of the
  // bare types application/json and application/javascript when the browser accepts it, 0.7 s
  // for a 60 kB zubov answer here; the explorer is served locally, uncompressed.
  std::string content_type = "application/json; charset=utf-8";
  std::string body;
  std::string filename;  // set: the body is a download (Content-Disposition)
};

// A request that gets no computed answer: its HTTP status (400 bad parameter, 403 a request
// from elsewhere than this server's page or a local client, 405/413 a method or a body the
// server does not take, 503 over the time budget, 500 a computation that failed) and the
// message the page shows.
struct ApiError {
  int status;
  std::string message;
};

// The error answer: {"error": message, "status": status}.
Response error_response(const ApiError& error);

// The query parameters as given, in order: name (no dashes) and value ("" for a flag).
using QueryParams = std::vector<std::pair<std::string, std::string>>;

// A request in canonical form: numbers normalised to their shortest round-trip decimal
// (`0.30` → `0.3`, `1,0,0.050` → `1,0,0.05`), `set` reduced to the last value per key, every
// option sorted by name, `model` a NAME or a file's canonical path (apps/explorer/model_folder.h).
// Equal canonical forms run the same command line: the cache key.
struct CanonicalRequest {
  std::string command;
  std::vector<std::pair<std::string, std::string>> options;  // value "" for a flag
  std::string revision;  // the model file's modification time, if a file

  // "command 4:name5:value ... 9:revision", each text after its length: no value can read as
  // another option.
  std::string key() const;
  // `command --json --name=value ... --flag`, for the command runner: each value is one token
  // after "=", so that no value is ever read as an option.
  std::vector<std::string> arguments() const;
};

// Throws ApiError 400 for a command not in api_commands(), an option it does not offer
// (offered_options.h: none names a file on the server), a value given to a flag or none to an
// option that takes one, an option given twice (other than set), a set without KEY=, and a
// model refused by resolve_model (`models_folder`: the canonical folder of serve --models, or
// empty). Bad values are left to the command, whose message names them.
CanonicalRequest canonical_request(const std::string& command, const QueryParams& params,
                                   const std::filesystem::path& models_folder);

// Runs `lyapkit ARGS...` (ARGS[0] the command) in this process and returns its --json object.
// Throws lyapkit::Error for bad input (a parse failure included, as the command's message).
using CommandRunner = std::function<nlohmann::json(const std::vector<std::string>& args)>;

// The answer to `request`, computed with `run` in the calling process. The body is the
// command's --json object, with for zubov and atrm on a 2-state model, and for ablm, also
// `region`: the boundary of the origin's star-shaped part of {V < level} as [[δ (rad,
// absolute), ω (rad/s)], ...] (sublevel_boundary of solvers/level/critical_level.h; null without a
// level) and `sep_delta`. codegen answers the header text (NAME.h), written to `scratch`, a
// private folder the caller made for this computation and removes. An Error gives status 400
// with its message.
Response compute(const CanonicalRequest& request, const CommandRunner& run,
                 const std::filesystem::path& scratch);

// What a computed answer tells the server for the computations it forks later: a zubov answer's
// trm_area (the built-in model's exact domain), or why it has none, is recorded for its
// parameter point (record_exact_domain_area of solvers/domain/coverage.h), so that the other
// degrees and φ there skip that domain. Call it where no computation is being forked (the server:
// under its lock).
void record_answer(const CanonicalRequest& request, const Response& response);

}  // namespace lyapkit::explorer
