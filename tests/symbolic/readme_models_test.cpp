// README.md's "Models as data" C++ example: the block in the README is the code below (checked
// line by line), and it runs and gives a verified level.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "solvers/level/critical_level.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Lines from the one starting with `first` up to the first blank line, each trimmed.
std::vector<std::string> block(const std::string& text, const std::string& first) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    const auto start = line.find_first_not_of(' ');
    const std::string trimmed = start == std::string::npos ? "" : line.substr(start);
    if (out.empty() && trimmed != first) continue;
    if (trimmed.empty()) break;
    out.push_back(trimmed);
  }
  return out;
}

lyapkit::CriticalLevelResult run_example() {
  // models-as-data example
  const lyapkit::ModelFile model = lyapkit::ModelFile::load("models/gfl_pll_lpf.toml", {"Tf=0.02"});
  lyapkit::ZubovOptions options;
  options.degree = 10;
  options.q = {1, 0, 0, 0.05, 0, 1};  // phi = x1^2 + 0.05 x2^2 + x3^2, graded order
  const lyapkit::ZubovResult zubov = lyapkit::zubov(model.taylor({9}), options);
  const lyapkit::CriticalLevelResult level =
      lyapkit::critical_level(zubov.V,
                              lyapkit::shifted_field(model.stage(lyapkit::Stage::kPostFault),
                                                     model.scenario().post_fault_equilibrium()),
                              lyapkit::CriticalLevelOptions::metric_rays());
  // level.c is the sampled critical level, level.verified says the dense (sampled) check passed

  return level;
}

TEST(ReadmeModels, ExampleIsThisCodeAndGivesAVerifiedLevel) {
  const std::string marker = "// models-as-data example";
  const auto readme = block(read(LYAPKIT_SOURCE_DIR "/README.md"), marker);
  const auto here =
      block(read(LYAPKIT_SOURCE_DIR "/tests/symbolic/readme_models_test.cpp"), marker);
  ASSERT_GE(readme.size(), 5u);
  EXPECT_EQ(readme, here);
  std::filesystem::current_path(LYAPKIT_SOURCE_DIR);
  const lyapkit::CriticalLevelResult level = run_example();
  ASSERT_TRUE(level.c.has_value()) << level.message;
  EXPECT_GT(*level.c, 0.0);
  EXPECT_TRUE(level.verified) << level.message;
}

}  // namespace
