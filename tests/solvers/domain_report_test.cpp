// The stability domain's reports (solvers/domain/domain_report.h) are what `lyapkit sd` prints.
#include "solvers/domain/domain_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "lib/gfl/gfl_system.h"
#include "tests/report_check.h"

namespace lyapkit {
namespace {

using nlohmann::json;

const std::vector<std::string> kTimings = {"TRM "};

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

// The traced domain of the built-in GFL converter ("builtin") and of the 2-state model files.
class TracedDomainReport : public ::testing::TestWithParam<std::string> {};

TEST_P(TracedDomainReport, IsWhatSdPrints) {
  const std::string& name = GetParam();
  const bool builtin = name == "builtin";
  const std::optional<ModelFile> file =
      builtin ? std::nullopt : std::optional<ModelFile>(ModelFile::load(model_path(name)));
  const TracedDomain d =
      builtin
          ? traced_domain(gfl_scenario(GflModel(Params{})), TrmOptions{}, OmegaCrOptions{})
          : traced_domain(file->scenario(), TrmOptions{}, OmegaCrOptions{}, domain_model(*file));
  test::expect_cli_prints(to_json(d), report(d), builtin ? "sd" : "sd --model " + model_path(name),
                          kTimings);
  const json j = json::parse(to_json(d));
  // The area's figure is the one the domain computes.
  EXPECT_DOUBLE_EQ(j["area"].get<double>(), d.domain.area());
  if (file) {
    EXPECT_EQ(j["model"], file->name());
    // ω_cr only where the first state is periodic (smib's δ; not van der Pol's x).
    EXPECT_EQ(d.omega_cr.has_value(), file->stage(Stage::kPostFault).states()[0].period.has_value())
        << name;
    return;
  }
  // The built-in's practical ω_cr lies in its bracket.
  ASSERT_TRUE(d.omega_cr && d.omega_cr->practical && d.omega_cr->practical_bracket[0] &&
              d.omega_cr->practical_bracket[1]);
  EXPECT_LE(*d.omega_cr->practical_bracket[0], *d.omega_cr->practical);
  EXPECT_LT(*d.omega_cr->practical, *d.omega_cr->practical_bracket[1]);
  EXPECT_EQ(j["omega_cr_practical"].get<double>(), *d.omega_cr->practical);
  EXPECT_FALSE(j.contains("model"));
}

INSTANTIATE_TEST_SUITE_P(Models, TracedDomainReport,
                         ::testing::Values("builtin", "smib", "vanderpol"));

TEST(DomainReport, SampledDomainIsWhatSdPrints) {
  const ModelFile file = ModelFile::load(model_path("gfl_pll_lpf"));
  const SampledDomain d =
      sampled_domain(file.scenario(), DomainSampleOptions{}, domain_model(file));
  test::expect_cli_prints(to_json(d), report(d), "sd --model " + model_path("gfl_pll_lpf"));
  const json j = json::parse(to_json(d));
  EXPECT_EQ(j["samples"], DomainSampleOptions{}.count);
  EXPECT_DOUBLE_EQ(j["domain_volume"].get<double>(),
                   d.sample.settled_count * d.sample.box_volume() / d.sample.count);
}

TEST(DomainReport, BoundaryCsvHasOneRowPerTracedPoint) {
  const ModelFile file = ModelFile::load(model_path("smib"));
  const TracedDomain d =
      traced_domain(file.scenario(), TrmOptions{}, OmegaCrOptions{}, domain_model(file));
  const std::string csv = boundary_csv(d.domain);
  size_t points = 0;
  for (const ManifoldBranch& b : d.domain.boundary()) points += b.points.size();
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), points + 1);
  EXPECT_EQ(csv.rfind("curve,uep_delta_rad,side,delta_rad,omega_rad_s\n", 0), 0u);
}

}  // namespace
}  // namespace lyapkit
