// `lyapkit serve` (apps/explorer): the API's answers are the CLI's --json objects, refusals are
// 400s with the library's message, a second identical request is a cache hit, a computation
// over the budget is stopped with a 503, and the server lives on.
#include <gtest/gtest.h>

// Before httplib.h (serve_process.h): its <resolv.h> defines `_res`, a name Eigen uses.
#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/explorer/serve_process.h"
#include "lib/gfl/model.h"
#include "lib/units.h"
#include "solvers/gfl/ablm.h"
#include "tests/apps/cli_runner.h"

namespace lyapkit::test {
namespace {

using explorer::ServeProcess;

// The answer's --json object without its timings (which differ between two runs).
// The answer without its wall-clock fields ("seconds", also the certificate's own).
nlohmann::json without_seconds(nlohmann::json j) {
  j.erase("seconds");
  if (j.contains("certify") && j["certify"].is_object()) j["certify"].erase("seconds");
  return j;
}

// V = Σ value·x1^i x2^j from --json `coefficients` ([i, j, value]), evaluated directly.
double evaluate(const nlohmann::json& coefficients, double x1, double x2) {
  double v = 0;
  for (const auto& t : coefficients)
    v += t[2].get<double>() * std::pow(x1, t[0].get<int>()) * std::pow(x2, t[1].get<int>());
  return v;
}

class Serve : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new ServeProcess(LYAPKIT_BIN); }
  static void TearDownTestSuite() { delete server_; }
  static ServeProcess* server_;
};
ServeProcess* Serve::server_ = nullptr;

TEST_F(Serve, ZubovAnswerIsTheCliJsonAndItsRegionLiesOnTheLevel) {
  ASSERT_GT(server_->port(), 0);
  auto client = server_->client();
  const auto res = client.Get("/api/zubov?degree=8&phi=1,0,0.05&set=Ki=120");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  nlohmann::json api = nlohmann::json::parse(res->body);
  const nlohmann::json cli = run_json("zubov --degree 8 --phi 1,0,0.05 --set Ki=120 --json");
  const nlohmann::json region = api["region"];
  const double sep = api["sep_delta"].get<double>();
  api.erase("region");
  api.erase("sep_delta");
  EXPECT_EQ(without_seconds(api), without_seconds(cli));
  EXPECT_EQ(sep, run_json("model --set Ki=120 --json")["sep"][0].get<double>());
  // Each point of the boundary (absolute δ) lies on V = c, or at the search radius of the rays
  // (|x1| = 2π or |x2| = 60 rad/s) where V never reaches c.
  const double c = cli["c"].get<double>();
  ASSERT_GT(region.size(), 100u);
  int on_level = 0;
  for (const auto& p : region) {
    const double x1 = p[0].get<double>() - sep, x2 = p[1].get<double>();
    if (std::abs(evaluate(cli["coefficients"], x1, x2) - c) < 1e-6 * c) ++on_level;
  }
  EXPECT_EQ(on_level, static_cast<int>(region.size()));
}

TEST_F(Serve, AblmAnswerIsTheCliJsonAndItsRegionLiesOnTheLevel) {
  auto client = server_->client();
  for (const std::string approx : {"ray", "trapezoid"}) {
    const auto res = client.Get("/api/ablm?approx=" + approx + "&set=Xc=0.3");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    nlohmann::json api = nlohmann::json::parse(res->body);
    const nlohmann::json cli = run_json("ablm --approx " + approx + " --set Xc=0.3 --json");
    const nlohmann::json region = api["region"];
    const double sep = api["sep_delta"].get<double>();
    api.erase("region");
    api.erase("sep_delta");
    EXPECT_EQ(without_seconds(api), without_seconds(cli)) << approx;
    EXPECT_EQ(sep, run_json("model --set Xc=0.3 --json")["sep"][0].get<double>());
    // Each point lies on ABLM's V = c (V rebuilt here by the library for the same model), or
    // at the search radius of the rays (|x1/2π|² + |x2/60|² = 1) where V stays below c: past
    // the closest UEP, where ABLM's sublevel set is not bounded.
    Params params;
    params.Xc = 0.3;
    const GflModel model(params);
    const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(),
                         approx == "ray" ? AblmApproximation::kRay : AblmApproximation::kTrapezoid);
    const double c = cli["c"].get<double>();
    ASSERT_GT(region.size(), 100u);
    int on_level = 0, at_radius = 0;
    for (const auto& p : region) {
      const Eigen::Vector2d x(p[0].get<double>() - sep, p[1].get<double>());
      if (std::abs(V.value(x) - c) < 1e-9 * c) ++on_level;
      if (std::abs(std::hypot(x[0] / (2 * kPi), x[1] / 60.0) - 1) < 1e-12 && V.value(x) < c)
        ++at_radius;
    }
    EXPECT_EQ(on_level + at_radius, static_cast<int>(region.size())) << approx;
    EXPECT_GT(on_level, static_cast<int>(region.size()) / 2) << approx;
  }
}

TEST_F(Serve, ZubovAtAnotherDegreeOfTheSamePointIsTheCliJson) {
  // The second degree at a parameter point reuses the exact domain's area the first answer
  // recorded (solvers/domain/coverage.h); its answer, coverage included, is still the CLI's.
  auto client = server_->client();
  for (const char* degree : {"6", "10"}) {
    const auto res =
        client.Get(std::string("/api/zubov?degree=") + degree + "&double=&set=Ki=110&rf=3");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    nlohmann::json api = nlohmann::json::parse(res->body);
    api.erase("region");
    api.erase("sep_delta");
    EXPECT_EQ(without_seconds(api),
              without_seconds(run_json(std::string("zubov --degree ") + degree +
                                       " --double --set Ki=110 --rf 3 --json")))
        << degree;
  }
}

TEST_F(Serve, EqualCanonicalQueriesAreOneCacheEntry) {
  auto client = server_->client();
  const auto first = client.Get("/api/zubov?degree=6&phi=1,0,0.05&set=Xc=0.36&set=Ki=100");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  // The same request spelt differently: numbers, order, a set overridden later.
  const auto second =
      client.Get("/api/zubov?set=Ki=50&phi=1.0,0,0.050&set=Ki=100.0&degree=6&set=Xc=0.360");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 200);
  EXPECT_EQ(second->get_header_value("X-Lyapkit-Cache"), "hit");
  EXPECT_EQ(second->body, first->body);  // seconds included: no second construction
}

TEST_F(Serve, BadParametersGive400WithTheCommandsMessage) {
  auto client = server_->client();
  const struct {
    const char* query;
    std::string message;  // the error text, or its start
  } cases[] = {
      {"/api/zubov?degree=50", run_lyapkit("zubov --degree 50 --json").err},
      {"/api/model?set=Ki=-1", run_lyapkit("model --set Ki=-1 --json").err},
      {"/api/model?set=Ic=5", run_lyapkit("model --set Ic=5 --json").err},
      {"/api/zubov?out=/tmp/x.h", "zubov: option 'out' is not offered by the API"},
      {"/api/codegen?method=zubov&out=/tmp/x.h", "codegen: option 'out' is not offered"},
      {"/api/sd?config=/etc/passwd", "sd: option 'config' is not offered by the API"},
      {"/api/zubov?model=../../etc/x", "zubov: model: '../../etc/x' is not a model name"},
      {"/api/zubov?degree=4&degree=5", "zubov: option 'degree' is given twice"},
      {"/api/zubov?set=Xc", "zubov: set: expected KEY=VALUE, got 'Xc'"},
      {"/api/certify?degree=4", "unknown API command 'certify'"},
      {"/api/zubov?bogus=1", "zubov: option 'bogus' is not offered by the API (options: "},
      {"/api/zubov?degree=", "zubov: option 'degree' needs a value (degree=VALUE)"},
  };
  for (const auto& c : cases) {
    const auto res = client.Get(c.query);
    ASSERT_TRUE(res) << c.query;
    EXPECT_EQ(res->status, 400) << c.query;
    const std::string error = nlohmann::json::parse(res->body)["error"].get<std::string>();
    std::string want = c.message;
    if (want.rfind("lyapkit: ", 0) == 0) want = want.substr(9, want.size() - 10);  // CLI line
    EXPECT_EQ(error.substr(0, want.size()), want) << c.query;
  }
}

TEST_F(Serve, CodegenAnswersTheHeaderTheCliWrites) {
  auto client = server_->client();
  const auto res =
      client.Get("/api/codegen?method=zubov&degree=6&phi=1,0,0.05&lang=cpp&name=explorer_v");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Disposition"), "attachment; filename=\"explorer_v.h\"");
  const TempDir dir;
  const auto file = dir.file("explorer_v.h");
  ASSERT_EQ(run_lyapkit("codegen --method zubov --degree 6 --phi 1,0,0.05 --lang cpp --name "
                        "explorer_v --out '" +
                        file.string() + "'")
                .status,
            0);
  EXPECT_EQ(res->body, read_text(file));
}

TEST_F(Serve, SimulateFromAStateIsTheCliJson) {
  auto client = server_->client();
  const auto res = client.Get("/api/simulate?from=1.2,8&degree=8");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(without_seconds(nlohmann::json::parse(res->body)),
            without_seconds(run_json("simulate --from 1.2,8 --degree 8 --json")));
}

TEST_F(Serve, StaticPageAndVendoredPlotLibraryAreServed) {
  auto client = server_->client();
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, read_text(LYAPKIT_SOURCE_DIR "/apps/explorer/static/index.html"));
  const auto plot = client.Get("/vendor/uPlot.iife.min.js");
  ASSERT_TRUE(plot);
  EXPECT_EQ(plot->status, 200);
  EXPECT_EQ(plot->body, read_text(LYAPKIT_SOURCE_DIR "/apps/explorer/vendor/uPlot.iife.min.js"));
  const auto missing = client.Get("/no-such-file");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(ServeBudget, AComputationOverTheBudgetIsStoppedWith503AndTheServerLivesOn) {
  ServeProcess server(LYAPKIT_BIN, {"--budget", "0.05"});
  ASSERT_GT(server.port(), 0);
  auto client = server.client();
  const auto res = client.Get("/api/zubov?degree=30");  // seconds of work (exact, M = 30)
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_NE(res->body.find("over its time budget of 0.05 s"), std::string::npos) << res->body;
  const auto after = client.Get("/api/models");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
  EXPECT_EQ(without_seconds(nlohmann::json::parse(after->body)), run_json("models --json"));
  EXPECT_TRUE(server.alive());
}

TEST(ServeOptions, ANonLocalHostNeedsAllowRemote) {
  const RunResult r = run_lyapkit("serve --host 0.0.0.0 --port 0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("serve: host 0.0.0.0 is not local"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--allow-remote"), std::string::npos) << r.err;
  EXPECT_EQ(line_count(r.err), 1);
  const RunResult budget = run_lyapkit("serve --budget 0 --port 0");
  EXPECT_EQ(budget.status, 1);
  EXPECT_NE(budget.err.find("serve: budget_seconds must be in (0, 3600] s, got 0"),
            std::string::npos)
      << budget.err;
}

}  // namespace
}  // namespace lyapkit::test
