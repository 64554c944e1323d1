// The `atrm` command (SPEC §7, §8), run as a separate process, over the built-in GFL converter and
// the model files smib, vanderpol and gfl_pll_lpf: the JSON contract keys, a region that passes
// the sampled level check, the prover's decision on it (certified only when proved, conservative
// only then), an eCCT below the real CCT, a model file's coverage of the simulated reference
// domain; the built-in's sound default certified and conservative, the paper's start refuted; bad
// input one stderr line naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "solvers/methods/atrm.h"
#include "symbolic/model/model_file.h"
#include "tests/apps/cli_runner.h"

namespace lyapkit {
namespace {

using namespace test;
using nlohmann::json;

const std::string kModels = std::string(LYAPKIT_SOURCE_DIR) + "/models/";

struct AtrmModel {
  std::string model;  // "gfl": the built-in
  std::string options;
  size_t states;
  bool fault;   // the model has a [fault] stage: an eCCT and a real CCT
  bool proved;  // the prover certifies the region (the built-in's sound default)
};

class CliAtrmModels : public ::testing::TestWithParam<AtrmModel> {};

TEST_P(CliAtrmModels, JsonIsSampledAndDecided) {
  const AtrmModel& m = GetParam();
  const RunResult r = run_lyapkit("atrm --model " + m.model + " " + m.options + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"t_s", "level", "ecct", "cct", "error", "certified", "conservative",
                          "coefficients", "seconds", "sampled", "decision", "certify"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j.at("sampled").get<bool>()) << j.at("message");
  // `certified` is the prover's decision on {V <= level}, the certificate's at that level.
  ASSERT_TRUE(j.at("certify").is_object());
  EXPECT_EQ(j.at("certify").at("level").get<double>(), j.at("level").get<double>());
  EXPECT_EQ(j.at("decision"), j.at("certify").at("decision"));
  EXPECT_EQ(j.at("certified").get<bool>(), j.at("decision") == "certified");
  if (m.proved) EXPECT_TRUE(j.at("certified").get<bool>()) << j.at("certify").at("proof_message");
  if (!j.at("certified").get<bool>())
    EXPECT_EQ(j.at("certify")
                  .at("proof_message")
                  .get<std::string>()
                  .rfind(j.at("decision").get<std::string>() + ": ", 0),
              0u);
  if (m.fault) {
    ASSERT_TRUE(j.at("ecct").is_number()) << j.at("ecct_message");
    ASSERT_TRUE(j.at("cct").is_number()) << j.at("ecct_message");
    EXPECT_LE(j.at("ecct").get<double>(), j.at("cct").get<double>());
    EXPECT_EQ(j.at("conservative").get<bool>(), j.at("certified").get<bool>());
  } else {
    EXPECT_TRUE(j.at("conservative").is_null());
  }
  EXPECT_EQ(j.at("t_s").size(), j.at("degrees").size());
  EXPECT_EQ(j.at("expansions").size(), j.at("degrees").size());
  ASSERT_FALSE(j.at("coefficients").empty());
  if (m.model == "gfl") {
    EXPECT_EQ(j.at("coefficients")[0].size(), 3u);  // [i, j, value]
    return;
  }
  EXPECT_EQ(j.at("model"), m.model);
  EXPECT_EQ(j.at("states").size(), m.states);
  EXPECT_EQ(j.at("coefficients")[0].at(0).size(), m.states);  // [alpha, value]
  EXPECT_TRUE(j.at("level_sampled").get<bool>());
  ASSERT_TRUE(j.at("check_c").is_number());
  EXPECT_GE(j.at("check_c").get<double>(), j.at("level").get<double>());
  ASSERT_TRUE(j.at("coverage").is_number()) << j.at("coverage_note");
  EXPECT_GT(j.at("coverage").get<double>(), 0.0);
  EXPECT_LE(j.at("coverage").get<double>(), 1.0);
}

TEST_P(CliAtrmModels, BadInputIsOneStderrLineNamingIt) {
  const AtrmModel& m = GetParam();
  std::vector<std::pair<std::string, std::string>> cases = {
      {"--v0 1,0", "v0 takes the"},
      {m.states == 2 ? "--v0 1,0,1" : "--v0 1,0,0,1,0,1", "v0 needs k0"},
      {"--degrees 31", "degrees must be 2..30"},
      {"--margin 2", "margin"},
      {"--k0 100 --degrees 4", "k0"}};
  if (m.model != "gfl")
    cases.insert(cases.end(),
                 {{"--rf 2", "--rf"}, {"--config '" + kModels + "smib.toml'", "--config"}});
  for (const auto& [args, what] : cases) {
    const RunResult r = run_lyapkit("atrm --model " + m.model + " " + args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << ": " << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, CliAtrmModels,
                         ::testing::Values(AtrmModel{"gfl", "--rf 1 --degrees 4,8,12", 2, true,
                                                     true},
                                           AtrmModel{"smib", "--degrees 4,6", 2, true, false},
                                           AtrmModel{"vanderpol", "", 2, false, false},
                                           AtrmModel{"gfl_pll_lpf", "", 3, true, false}),
                         [](const auto& info) { return info.param.model; });

TEST(CliAtrm, UnknownModelIsOneStderrLine) {
  const RunResult r = run_lyapkit("atrm --model no_such_model");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no_such_model"), std::string::npos) << r.err;
}

TEST(CliAtrm, ThreeStatePllWithFilterIsTheLibrarys) {
  const std::string lpf = kModels + "gfl_pll_lpf.toml";
  const nlohmann::json j = run_json("atrm --model '" + lpf + "' --json");
  EXPECT_EQ(j.at("model"), "gfl_pll_lpf");
  // The level and the reported expansion are the library's (the same deterministic computation).
  AtrmOptions o;
  o.estimate_cct = false;  // k0 and the reported expansion do not depend on the eCCT or the proof
  o.certify = false;
  const ModelFile model = ModelFile::load(lpf);
  const AtrmResult r = atrm(model.scenario(), o);
  EXPECT_EQ(j.at("k0").get<double>(), r.k0);
  EXPECT_EQ(j.at("degree").get<int>(), r.reported().degree);
}

TEST(CliAtrm, PaperStartIsRefutedAndNotConservative) {
  const RunResult r = run_lyapkit("atrm --v0 1,0,0.01 --k0 0.8 --degrees 4,8 --rf 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["sampled"].get<bool>());
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_FALSE(j["conservative"].get<bool>());
  EXPECT_EQ(j["decision"], "refuted");
  const json& x = j["certify"]["counterexample"];
  ASSERT_TRUE(x.is_object());
  EXPECT_LE(x["v"][1].get<double>(), 0.8);
  EXPECT_GT(x["vdot"][0].get<double>(), 0);
}

// Issue 21: K_p = 5 said certified from the sampled check while the prover left boxes next to
// the SEP undecided; now `certified` is the prover's, and it proves the region.
TEST(CliAtrm, Kp5IsCertifiedByTheProver) {
  const json j = run_json("atrm --set Kp=5 --json");
  EXPECT_TRUE(j["sampled"].get<bool>());
  EXPECT_EQ(j["certify"]["level"].get<double>(), j["level"].get<double>());
  EXPECT_EQ(j["decision"], j["certify"]["decision"]);
  EXPECT_EQ(j["decision"], "certified") << j["certify"]["proof_message"];
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["certify"]["failing_count"].get<long>(), 0);
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  const RunResult text = run_lyapkit("atrm --set Kp=5");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("decision      certified"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("verified"), std::string::npos) << text.out;
}

TEST(CliAtrm, ReportsTheBestSampledExpansionAtKp20) {
  // The case: at K_p = 20 the expansions 14, 18, 22 cannot grow past the degree-10
  // one, which passes its sampled check; the result must be it (or a better one), not the last,
  // and the prover certifies it.
  const RunResult r = run_lyapkit("atrm --set Kp=20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["sampled"].get<bool>());
  EXPECT_TRUE(j["certified"].get<bool>()) << j["certify"]["proof_message"];
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_EQ(j["reported"], "best sampled expansion");
  EXPECT_GE(j["degree"].get<int>(), 10);
  // Independently: the degree-10 expansion alone passes; the result is at least as good.
  const RunResult ten = run_lyapkit("atrm --set Kp=20 --degrees 6,10 --json");
  ASSERT_EQ(ten.status, 0) << ten.err;
  const json t = json::parse(ten.out);
  ASSERT_TRUE(t["sampled"].get<bool>());
  EXPECT_GE(j["ecct"].get<double>(), t["ecct"].get<double>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  // Every expansion with its status, and why t_s stopped it.
  ASSERT_EQ(j["expansions"].size(), 5u);
  for (const auto& x : j["expansions"]) {
    EXPECT_TRUE(x.contains("status")) << x;
    EXPECT_NE(x["t_s_reason"].get<std::string>().find("level check failed"), std::string::npos)
        << x;
    if (!x["sampled"].get<bool>()) {
      EXPECT_NE(x["reason"].get<std::string>().find("level check failed"), std::string::npos);
    }
  }
  // The coefficients are the reported expansion's.
  int top = 0;
  for (const auto& c : j["coefficients"]) top = std::max(top, c[0].get<int>() + c[1].get<int>());
  EXPECT_LE(top, j["degree"].get<int>());
}

TEST(CliAtrm, PaperStartNamesBothArcsWhereItsVdotIsPositive) {
  const RunResult r = run_lyapkit("atrm --v0 1,0,0.01 --k0 0.8 --degrees 4 --rf 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json arcs = json::parse(r.out)["start_vdot_positive_arcs"];
  ASSERT_EQ(arcs.size(), 2u);
  for (const auto& a : arcs) {
    EXPECT_EQ(a["from"].size(), 2u);
    EXPECT_EQ(a["to"].size(), 2u);
    EXPECT_GT(a["max_vdot"].get<double>(), 0.0);
  }
}

}  // namespace
}  // namespace lyapkit
