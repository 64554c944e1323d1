// `lyapkit serve` against an attacker and a careless client (issue 22): option text and paths in
// a query never reach a file outside the served folder (nothing there is created, changed or
// read), the model is a shipped name or a file of --models DIR, codegen writes only into a fresh
// private folder that goes on every path, a foreign Host or another site's page is refused,
// every answer carries nosniff and the page a strict policy it can live with, slow clients and
// bodies do not tie up the server, and the cache is bounded in bytes.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

// Before httplib.h (serve_process.h): its <resolv.h> defines `_res`, a name Eigen uses.
#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/explorer/serve_process.h"
#include "tests/apps/cli_runner.h"

namespace lyapkit::test {
namespace {

namespace fs = std::filesystem;
using explorer::ServeProcess;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// ---- raw HTTP, for what httplib's client would not send ------------------------------------

// A TCP connection to 127.0.0.1:port (-1 if refused).
int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends what it can of `data` (false once the server has closed or reset the connection).
bool send_all(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// Everything the server sends until it closes the connection or `timeout_s` passes.
std::string receive_all(int fd, double timeout_s) {
  std::string out;
  char buffer[65536];
  const auto start = Clock::now();
  while (seconds_since(start) < timeout_s) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

// Whether the server closed (or reset) `fd` within `timeout_s`.
bool closed_within(int fd, double timeout_s) {
  const auto start = Clock::now();
  char byte;
  while (seconds_since(start) < timeout_s) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if (::recv(fd, &byte, 1, 0) <= 0) return true;
  }
  return false;
}

struct RawAnswer {
  int status = 0;                              // 0: no HTTP answer
  std::map<std::string, std::string> headers;  // names lower-case
  std::string body;
  // The header's value, "" if absent (`name` lower-case).
  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

RawAnswer parse_answer(const std::string& text) {
  RawAnswer a;
  const std::size_t end = text.find("\r\n\r\n");
  if (text.rfind("HTTP/1.1 ", 0) != 0 || end == std::string::npos) return a;
  a.status = std::stoi(text.substr(9, 3));
  std::istringstream lines(text.substr(0, end));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    const std::size_t colon = line.find(':');
    std::string name = line.substr(0, colon);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    a.headers[name] = line.substr(colon + 2);
  }
  a.body = text.substr(end + 4);
  return a;
}

// One request as given (request line and headers), its answer.
RawAnswer exchange(int port, const std::string& head) {
  const int fd = connect_to(port);
  EXPECT_GE(fd, 0);
  send_all(fd, head);
  const RawAnswer a = parse_answer(receive_all(fd, 10));
  ::close(fd);
  return a;
}

std::string get_with_host(const std::string& path, const std::string& host,
                          const std::string& extra = "") {
  return "GET " + path + " HTTP/1.1\r\n" + (host.empty() ? "" : "Host: " + host + "\r\n") + extra +
         "\r\n";
}

// The server's resident memory, kB (VmRSS of /proc/PID/status).
long resident_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

std::string error_of(const std::string& body) {
  try {
    return nlohmann::json::parse(body).at("error").get<std::string>();
  } catch (const std::exception&) {
    return "(not an error answer: " + body.substr(0, 200) + ")";
  }
}

// `text` with every character outside [A-Za-z0-9/._-] %-encoded, for a query.
std::string url(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '_' || c == '-')
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

// ---- files that must stay as they are ------------------------------------------------------

struct FileState {
  bool exists = false;
  std::string content;
  fs::file_time_type modified;
  bool operator==(const FileState& o) const {
    return exists == o.exists && content == o.content && modified == o.modified;
  }
};

// Every entry under `root` (links not followed) with its content and modification time.
std::map<std::string, FileState> snapshot(const fs::path& root) {
  std::map<std::string, FileState> out;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    FileState s;
    s.exists = true;
    s.modified = fs::symlink_status(entry.path()).type() == fs::file_type::symlink
                     ? fs::file_time_type()
                     : fs::last_write_time(entry.path());
    if (entry.is_regular_file() && !entry.is_symlink()) s.content = read_text(entry.path());
    out[entry.path().string()] = s;
  }
  return out;
}

constexpr const char* kSecretKey = "zz_secret_key_4711";
constexpr const char* kOutsideMarker = "outside_marker_5521";

// A folder outside the served one (files an attacker aims at), the served models folder
// (--models) with one good model and links out of it, and the server's temp folder (TMPDIR).
class ServeSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new TempDir;
    outside_ = root_->file("outside");
    served_ = root_->file("served");
    temp_ = root_->file("tmp");
    for (const fs::path& dir : {outside_, served_, temp_}) fs::create_directories(dir);
    write_text(outside_ / "victim.csv", "existing content\n");
    write_text(outside_ / "victim.h", "// existing header\n");
    write_text(outside_ / "secret.toml", std::string(kSecretKey) + " = 1\n");
    std::string model = read_text(LYAPKIT_SOURCE_DIR "/models/vanderpol.toml");
    write_text(outside_ / "outside.toml",
               std::regex_replace(model, std::regex("vanderpol"), kOutsideMarker));
    write_text(served_ / "good.toml", model);
    fs::create_symlink(outside_ / "outside.toml", served_ / "link.toml");
    fs::create_symlink(outside_, served_ / "sublink");
    server_ =
        new ServeProcess(LYAPKIT_BIN, {"--models", served_.string()}, {"TMPDIR=" + temp_.string()});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete root_;
  }

  static RawAnswer get(const std::string& path) {
    return exchange(server_->port(), get_with_host(path, local_host()));
  }
  static std::string local_host() { return "127.0.0.1:" + std::to_string(server_->port()); }

  static TempDir* root_;
  static fs::path outside_, served_, temp_;
  static ServeProcess* server_;
};
TempDir* ServeSecurity::root_ = nullptr;
fs::path ServeSecurity::outside_, ServeSecurity::served_, ServeSecurity::temp_;
ServeProcess* ServeSecurity::server_ = nullptr;

TEST_F(ServeSecurity, OptionTextAndPathsAreRefusedAndNoFileOutsideIsTouched) {
  ASSERT_GT(server_->port(), 0);
  const std::string o = outside_.string();
  const auto before = std::make_pair(snapshot(outside_), snapshot(served_));
  // The CLI's own message for an option value that reads as option text (the API passes it as
  // --degree=VALUE, one token).
  const std::string degree_message =
      run_lyapkit("zubov '--degree=--svg=" + o + "/new3.svg' --json").err;
  const std::string set_message =
      run_lyapkit("model '--set=--config=" + o + "/secret.toml' --json").err;
  const struct {
    std::string query;
    std::string message;  // the error's start
  } cases[] = {
      {"/api/sd?" + url("csv=" + o + "/victim.csv") + "=",
       "sd: option 'csv=" + o + "/victim.csv' is not offered by the API"},
      {"/api/sd?" + url("svg=" + o + "/new.svg") + "=",
       "sd: option 'svg=" + o + "/new.svg' is not offered by the API"},
      {"/api/sd?csv=" + url(o + "/victim.csv"), "sd: option 'csv' is not offered by the API"},
      {"/api/simulate?fault-duration=0.1&" + url("trace=" + o + "/trace.csv") + "=",
       "simulate: option 'trace=" + o + "/trace.csv' is not offered by the API"},
      {"/api/simulate?fault-duration=0.1&trace=" + url(o + "/trace.csv"),
       "simulate: option 'trace' is not offered by the API"},
      {"/api/zubov?degree=4&double=" + url("--svg=" + o + "/new2.svg"),
       "zubov: option 'double' is a flag and takes no value, got '--svg=" + o + "/new2.svg'"},
      {"/api/zubov?degree=" + url("--svg=" + o + "/new3.svg"),
       degree_message.substr(9, degree_message.size() - 10)},  // without "lyapkit: ", "\n"
      {"/api/zubov?" + url("--svg") + "=" + url(o + "/new4.svg"),
       "zubov: option '--svg' is not offered by the API"},
      {"/api/model?set=Rf_ohm=3&" + url("config=" + o + "/secret.toml") + "=",
       "model: option 'config=" + o + "/secret.toml' is not offered by the API"},
      {"/api/model?config=" + url(o + "/secret.toml"),
       "model: option 'config' is not offered by the API"},
      {"/api/model?set=" + url("--config=" + o + "/secret.toml"),
       set_message.substr(9, set_message.size() - 10)},
      {"/api/model?" + url("model=" + o + "/outside.toml") + "=",
       "model: option 'model=" + o + "/outside.toml' is not offered by the API"},
      {"/api/model?model=" + url(o + "/outside.toml"),
       "model: model: '" + o + "/outside.toml' is an absolute path"},
      {"/api/model?model=../outside/outside.toml",
       "model: model: '../outside/outside.toml' leaves the models folder ('..')"},
      {"/api/model?model=link.toml", "model: model: 'link.toml' leads outside the models folder"},
      {"/api/model?model=sublink/outside.toml",
       "model: model: 'sublink/outside.toml' leads outside the models folder"},
      {"/api/model?model=sublink/secret.toml",
       "model: model: 'sublink/secret.toml' leads outside the models folder"},
      {"/api/model?model=nothing.toml", "model: model: 'nothing.toml' is not a file in the models"},
      {"/api/codegen?method=zubov&out=" + url(o + "/victim.h"),
       "codegen: option 'out' is not offered by the API"},
      {"/api/codegen?method=zubov&" + url("out=" + o + "/victim.h") + "=",
       "codegen: option 'out=" + o + "/victim.h' is not offered by the API"},
  };
  for (const auto& c : cases) {
    const RawAnswer a = get(c.query);
    EXPECT_EQ(a.status, 400) << c.query << "\n" << a.body;
    const std::string error = error_of(a.body);
    EXPECT_EQ(error.substr(0, c.message.size()), c.message) << c.query;
    EXPECT_EQ(error.find('\n'), std::string::npos) << c.query;  // one line
    EXPECT_EQ(a.body.find(kSecretKey), std::string::npos) << c.query;
    EXPECT_EQ(a.body.find(kOutsideMarker), std::string::npos) << c.query;
  }
  // Nothing created, changed or removed, outside the served folder or in it.
  EXPECT_EQ(std::make_pair(snapshot(outside_), snapshot(served_)), before);
}

// A model --json object without its equations' text, whose term order is GiNaC's and differs
// between processes ("x1+x2*(-1+x1^2)" or "(-1+x1^2)*x2+x1").
nlohmann::json without_equations(nlohmann::json j) {
  for (auto& [name, stage] : j["stages"].items()) stage.erase("equations");
  return j;
}

TEST_F(ServeSecurity, AModelFileOfTheServedFolderIsServedAndAnEditIsANewAnswer) {
  const fs::path good = fs::canonical(served_ / "good.toml");
  const RawAnswer first = get("/api/model?model=good.toml");
  ASSERT_EQ(first.status, 200) << first.body;
  EXPECT_EQ(without_equations(nlohmann::json::parse(first.body)),
            without_equations(run_json("model --model '" + good.string() + "' --json")));
  // The same file edited (mu = 2, a later modification time): not the cached answer.
  write_text(good, std::regex_replace(read_text(good), std::regex("mu = 1.0"), "mu = 2.0"));
  fs::last_write_time(good, fs::last_write_time(good) + std::chrono::seconds(2));
  const RawAnswer edited = get("/api/model?model=good.toml");
  ASSERT_EQ(edited.status, 200) << edited.body;
  EXPECT_EQ(edited.header("x-lyapkit-cache"), "miss");
  EXPECT_EQ(without_equations(nlohmann::json::parse(edited.body)),
            without_equations(run_json("model --model '" + good.string() + "' --json")));
  EXPECT_NE(edited.body, first.body);
}

TEST_F(ServeSecurity, EveryOfferedOptionIsTheCommandsOwnAndNoneNamesAFile) {
  // Options naming a file to write or read (codegen's --certificate) and output formats.
  const std::set<std::string> not_offered = {"config", "out",      "svg",  "csv",        "trace",
                                             "json",   "progress", "help", "certificate"};
  for (const std::string command :
       {"model", "models", "sd", "zubov", "ablm", "atrm", "simulate", "codegen"}) {
    const RawAnswer a = get("/api/" + command + "?zz-none=1");
    ASSERT_EQ(a.status, 400) << command;
    // "COMMAND: option 'zz-none' is not offered by the API (options: a, b, ...)"
    const std::string error = error_of(a.body);
    std::set<std::string> offered;
    const std::size_t list = error.find("(options: ");
    if (list != std::string::npos) {
      std::stringstream names(error.substr(list + 10, error.size() - list - 11));
      for (std::string name; std::getline(names, name, ',');)
        offered.insert(name.substr(name.find_first_not_of(' ')));
    } else {
      EXPECT_NE(error.find("(it takes no options)"), std::string::npos) << error;
    }
    // The command's own options: the lines of its --help that start with one.
    std::stringstream help(run_lyapkit(command + " --help").out);
    std::set<std::string> own;
    const std::regex option(R"(^\s+(-[a-z],)?--([a-z][a-z0-9-]*))");
    std::smatch m;
    for (std::string line; std::getline(help, line);)
      if (std::regex_search(line, m, option)) own.insert(m[2]);
    EXPECT_GT(own.size(), 1u) << command;
    for (const std::string& name : offered) {
      EXPECT_EQ(own.count(name), 1u) << command << ": offers --" << name << ", not its option";
      EXPECT_EQ(not_offered.count(name), 0u) << command << ": offers --" << name;
    }
    for (const std::string& name : own)  // and nothing useful is left out
      EXPECT_TRUE(offered.count(name) == 1 || not_offered.count(name) == 1)
          << command << ": --" << name << " is neither offered nor refused";
  }
}

TEST_F(ServeSecurity, CodegenWritesOnlyIntoAFreshPrivateFolderRemovedOnEveryPath) {
  // The former predictable folder, planted with a link to a file outside.
  const fs::path planted = temp_ / ("lyapkit-serve-" + std::to_string(server_->pid()));
  fs::create_directories(planted);
  fs::create_symlink(outside_ / "victim.h", planted / "header.h");
  const auto before = snapshot(outside_);
  const RawAnswer ok =
      get("/api/codegen?method=zubov&degree=4&double=&uncertified=&lang=c&name=sec_v");
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_NE(ok.body.find("sec_v"), std::string::npos);
  const RawAnswer bad = get("/api/codegen?method=zubov&degree=4&lang=cobol");
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_NE(error_of(bad.body).find("cobol"), std::string::npos) << bad.body;
  {
    ServeProcess slow(LYAPKIT_BIN, {"--budget", "0.05"}, {"TMPDIR=" + temp_.string()});
    ASSERT_GT(slow.port(), 0);
    const RawAnswer over =
        exchange(slow.port(), get_with_host("/api/codegen?method=zubov&degree=24",
                                            "127.0.0.1:" + std::to_string(slow.port())));
    EXPECT_EQ(over.status, 503) << over.body;
  }
  EXPECT_EQ(snapshot(outside_), before);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(temp_)) left.push_back(entry.path().string());
  EXPECT_EQ(left, std::vector<std::string>{planted.string()});  // no private folder left
  fs::remove_all(planted);
}

TEST_F(ServeSecurity, AForeignHostOrAnotherSitesPageIsRefused) {
  const std::string port = std::to_string(server_->port());
  const std::string local = "127.0.0.1:" + port;
  const struct {
    std::string path, host, extra;
    int status;
    std::string message;  // part of the refusal
  } cases[] = {
      {"/api/models", local, "", 200, ""},
      {"/api/models", "localhost:" + port, "", 200, ""},
      {"/api/models", "LocalHost:" + port, "", 200, ""},
      {"/api/models", "[::1]:" + port, "", 200, ""},
      {"/api/models", "localhost", "", 200, ""},
      {"/", local, "", 200, ""},
      {"/api/models", "evil.example:" + port, "", 403, "Host 'evil.example:" + port + "'"},
      {"/api/models", "127.0.0.1.evil.example:" + port, "", 403, "Host '127.0.0.1.evil.example"},
      {"/api/models", "localhost.evil.example:" + port, "", 403, "Host 'localhost.evil.example"},
      {"/api/models", "127.0.0.1.nip.io:" + port, "", 403, "Host '127.0.0.1.nip.io"},
      {"/api/models", "localhost.:" + port, "", 403, "Host 'localhost.:"},
      {"/api/models", "[0:0:0:0:0:0:0:1]:" + port, "", 403, "Host '[0:0:0:0:0:0:0:1]"},
      {"/api/models", "localhost:1", "", 403, "Host 'localhost:1' is not a local name"},
      {"/api/models", "", "", 403, "GET /api/models: no Host header"},
      {"/", "evil.example", "", 403, "Host 'evil.example'"},  // the page too
      {"/api/models", local, "Sec-Fetch-Site: cross-site\r\n", 403, "Sec-Fetch-Site: cross-site"},
      {"/api/models", local, "Sec-Fetch-Site: same-site\r\n", 403, "Sec-Fetch-Site: same-site"},
      {"/api/models", local, "Sec-Fetch-Site: Cross-Site\r\n", 403, "Sec-Fetch-Site: cross-site"},
      {"/api/models", local, "Sec-Fetch-Site: same-origin\r\n", 200, ""},
      {"/api/models", local, "Sec-Fetch-Site: none\r\n", 200, ""},
      {"/", local, "Sec-Fetch-Site: cross-site\r\n", 200, ""},  // a link to the page
  };
  for (const auto& c : cases) {
    const RawAnswer a = exchange(server_->port(), get_with_host(c.path, c.host, c.extra));
    EXPECT_EQ(a.status, c.status) << c.path << " Host: " << c.host << " " << c.extra << a.body;
    if (c.status == 403) {
      EXPECT_NE(error_of(a.body).find(c.message), std::string::npos) << error_of(a.body);
    }
  }
  // With --allow-remote any Host is answered (the server is meant for other machines).
  ServeProcess remote(LYAPKIT_BIN, {"--allow-remote"});
  ASSERT_GT(remote.port(), 0);
  EXPECT_EQ(exchange(remote.port(), get_with_host("/api/models", "evil.example")).status, 200);
}

TEST_F(ServeSecurity, EveryAnswerIsNosniffAndThePageLivesWithItsStrictPolicy) {
  const std::string host = local_host();
  for (const auto& [path, status] :
       std::vector<std::pair<std::string, int>>{{"/", 200},
                                                {"/explorer.js", 200},
                                                {"/explorer.css", 200},
                                                {"/vendor/uPlot.iife.min.js", 200},
                                                {"/api/models", 200},
                                                {"/api/zubov?zz-none=1", 400},
                                                {"/no-such-file", 404}}) {
    const RawAnswer a = get(path);
    EXPECT_EQ(a.status, status) << path;
    EXPECT_EQ(a.header("x-content-type-options"), "nosniff") << path;
  }
  EXPECT_EQ(exchange(server_->port(), get_with_host("/", "evil.example"))
                .header("x-content-type-options"),
            "nosniff");
  const std::string policy = get("/").header("content-security-policy");
  EXPECT_NE(policy.find("default-src 'none'"), std::string::npos) << policy;
  EXPECT_NE(policy.find("script-src 'self'"), std::string::npos) << policy;
  EXPECT_NE(policy.find("connect-src 'self'"), std::string::npos) << policy;
  EXPECT_EQ(policy.find("unsafe"), std::string::npos) << policy;
  // The page under it: no inline script, style or handler, every script and style its own.
  const std::string page = read_text(LYAPKIT_SOURCE_DIR "/apps/explorer/static/index.html");
  const std::regex script("<script([^>]*)>"), link("<link([^>]*)>");
  int scripts = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), script);
       it != std::sregex_iterator(); ++it, ++scripts)
    EXPECT_TRUE(std::regex_search((*it)[1].str(), std::regex(R"( src="/[a-zA-Z])"))) << (*it)[0];
  EXPECT_EQ(scripts, 2);  // uPlot and explorer.js
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator();
       ++it)
    EXPECT_TRUE(std::regex_search((*it)[1].str(), std::regex(R"( href="(/[a-zA-Z]|data:))")))
        << (*it)[0];
  EXPECT_EQ(page.find("<style"), std::string::npos);
  EXPECT_FALSE(std::regex_search(page, std::regex(R"(\s(style|on[a-z]+)=)")));
  for (const char* file : {"/apps/explorer/static/explorer.js",
                           "/apps/explorer/vendor/uPlot.iife.min.js"}) {  // no eval either
    const std::string code = read_text(std::string(LYAPKIT_SOURCE_DIR) + file);
    EXPECT_FALSE(std::regex_search(code, std::regex(R"(\beval\(|new Function\()"))) << file;
  }
}

TEST(ServeSecuritySlow, SlowClientsAreCutAndDoNotHoldTheServer) {
  ServeProcess server(LYAPKIT_BIN, {"--threads", "8"});  // the issue's: all 8 threads were held
  const int port = server.port();
  ASSERT_GT(port, 0);
  auto client = server.client();
  ASSERT_TRUE(client.Get("/api/models"));  // cached: what follows measures waiting alone
  const std::string head = get_with_host("/api/models", "127.0.0.1:" + std::to_string(port));
  // Ten clients sending a byte a second, as in the issue, and one sending a byte every 0.2 s
  // (a per-read timeout would never cut it).
  struct Slow {
    int fd;
    double period_s;
  };
  std::vector<Slow> slow;
  for (int i = 0; i < 10; ++i) slow.push_back({connect_to(port), 1.0});
  slow.push_back({connect_to(port), 0.2});
  std::atomic<bool> stop{false};
  std::vector<std::thread> senders;
  for (const Slow& s : slow)
    senders.emplace_back([&stop, &head, s] {
      for (std::size_t i = 0; i < head.size() && !stop; ++i) {
        if (!send_all(s.fd, head.substr(i, 1))) return;
        std::this_thread::sleep_for(std::chrono::duration<double>(s.period_s));
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto start = Clock::now();
  const auto res = client.Get("/api/models");
  const double waited = seconds_since(start);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_LT(waited, 2.0) << "/api/models took " << waited << " s beside the slow clients";
  // Each slow connection is closed by the server: its head did not arrive within 1 s.
  for (const Slow& s : slow) EXPECT_TRUE(closed_within(s.fd, 3.0)) << "period " << s.period_s;
  stop = true;
  for (auto& t : senders) t.join();
  for (const Slow& s : slow) ::close(s.fd);
}

TEST_F(ServeSecurity, ABodyOrAnOverlongHeadIsRefusedUnread) {
  const int port = server_->port();
  const std::string host = "Host: " + local_host() + "\r\n";
  const long resident_before = resident_kb(server_->pid());
  // Refused from the headers, before any body byte was sent.
  const struct {
    std::string head;
    int status;
  } cases[] = {
      {"POST /api/models HTTP/1.1\r\n" + host + "Content-Length: 400000000\r\n\r\n", 405},
      {"PUT /api/models HTTP/1.1\r\n" + host + "Transfer-Encoding: chunked\r\n\r\n", 405},
      {"GET /api/models HTTP/1.1\r\n" + host + "Content-Length: 400000000\r\n\r\n", 413},
      {"GET /api/models HTTP/1.1\r\n" + host + "Transfer-Encoding: chunked\r\n\r\n", 413},
      {"HEAD / HTTP/1.1\r\n" + host + "Content-Length: 400000000\r\n\r\n", 413},
  };
  for (const auto& c : cases) {
    const auto start = Clock::now();
    const RawAnswer a = exchange(port, c.head);  // returns when the server closes
    EXPECT_EQ(a.status, c.status) << c.head;
    EXPECT_LT(seconds_since(start), 2.0) << c.head;
    if (c.head.rfind("HEAD", 0) != 0) {
      EXPECT_NE(error_of(a.body).find("/api/models"), std::string::npos);
    }
  }
  // 64 MB actually sent after a refused head, and a head line of 16 MB: the server stops
  // taking them (the connection is closed or reset long before) and its memory stays.
  {
    const int fd = connect_to(port);
    send_all(fd, "POST /api/models HTTP/1.1\r\n" + host + "Content-Length: 64000000\r\n\r\n");
    std::size_t sent = 0;
    const std::string megabyte(1000000, 'x');
    while (sent < 64 && send_all(fd, megabyte)) ++sent;
    EXPECT_LT(sent, 64u);
    ::close(fd);
  }
  {
    const int fd = connect_to(port);
    std::size_t sent = 0;
    const std::string megabyte(1000000, 'a');
    send_all(fd, "GET /");
    while (sent < 16 && send_all(fd, megabyte)) ++sent;
    EXPECT_LT(sent, 16u);
    ::close(fd);
  }
  EXPECT_LT(resident_kb(server_->pid()) - resident_before, 8 * 1024);
  EXPECT_EQ(get("/api/models").status, 200);  // and it serves on
}

TEST(ServeSecurityCache, TheCacheIsBoundedInBytes) {
  ServeProcess server(LYAPKIT_BIN, {"--cache-mb", "0.02"});  // 20 000 bytes
  ASSERT_GT(server.port(), 0);
  auto client = server.client();
  const auto ask = [&client](const std::string& xc) {
    const auto res = client.Get("/api/model?set=Xc=" + xc);
    EXPECT_TRUE(res);
    EXPECT_EQ(res->status, 200);
    return std::make_pair(res->get_header_value("X-Lyapkit-Cache"), res->body.size());
  };
  EXPECT_EQ(ask("0.3").first, "miss");
  EXPECT_EQ(ask("0.3").first, "hit");
  // Answers of about 2 kB: after 20 kB of others, the first is gone, the newest kept.
  std::size_t others = 0;
  for (int i = 1; others <= 20000; ++i) {
    const auto [cache, bytes] = ask(fmt::format("0.3{:02d}", i));
    EXPECT_EQ(cache, "miss");
    others += bytes;
  }
  EXPECT_EQ(ask("0.3").first, "miss");
  EXPECT_EQ(ask("0.3").first, "hit");
  // An answer larger than the whole cache (sd's domain, about 400 kB) is never kept.
  const auto sd = client.Get("/api/sd");
  ASSERT_TRUE(sd);
  ASSERT_EQ(sd->status, 200);
  EXPECT_GT(sd->body.size(), 20000u);
  const auto again = client.Get("/api/sd");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->get_header_value("X-Lyapkit-Cache"), "miss");
}

}  // namespace
}  // namespace lyapkit::test
