// The models' descriptions (solvers/model_report.h) are what `lyapkit model` prints, for the
// built-in GFL converter and the model files.
#include "solvers/model_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/report_check.h"

namespace lyapkit {
namespace {

using nlohmann::json;

// "builtin" (the built-in GFL converter) or a model file's name.
class ModelReport : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelReport, DescriptionIsWhatModelPrints) {
  if (GetParam() == "builtin") {
    const GflModel model{Params{}};
    test::expect_cli_prints(to_json(model), report(model), "model");
    return;
  }
  const std::string path = std::string(LYAPKIT_SOURCE_DIR) + "/models/" + GetParam() + ".toml";
  const ModelFile file = ModelFile::load(path);
  test::expect_cli_prints(to_json(file), report(file), "model --model " + path);
}

INSTANTIATE_TEST_SUITE_P(Models, ModelReport,
                         ::testing::Values("builtin", "smib", "vanderpol", "gfl_pll_lpf", "gfl"));

TEST(ModelReportFields, BuiltInScrAndSepAreTheModels) {
  const GflModel model{Params{}};
  const json j = json::parse(to_json(model));
  EXPECT_DOUBLE_EQ(j["scr"].get<double>(), scr(model));
  EXPECT_DOUBLE_EQ(j["stages"]["post-fault"]["sep"][0].get<double>(), model.sep_delta());
}

TEST(ModelReportFields, ModelFileStatesStabilityAndEquationsAreTheFiles) {
  for (const char* name : {"smib", "vanderpol", "gfl_pll_lpf", "gfl"}) {
    const ModelFile file =
        ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
    const json j = json::parse(to_json(file));
    EXPECT_EQ(j["states"].size(), static_cast<size_t>(file.dimension())) << name;
    // The post-fault SEP is stable by its linearisation (the scenario requires Hurwitz).
    EXPECT_TRUE(j["stages"]["post-fault"]["hurwitz"].get<bool>()) << name;
    // The equations are the stage's (left out of the comparison with the CLI's).
    EXPECT_EQ(j["stages"]["post-fault"]["equations"].get<std::vector<std::string>>(),
              file.stage(Stage::kPostFault).equations())
        << name;
  }
}

}  // namespace
}  // namespace lyapkit
