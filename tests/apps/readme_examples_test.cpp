// Every `build/bin/lyapkit ...` example in README.md's Examples block runs as documented:
// exit 0, or, where the line says "# fails", a non-zero exit with one stderr line.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"

namespace {

using namespace lyapkit::test;

struct Example {
  std::string args;
  bool fails;
};

std::vector<Example> readme_examples() {
  std::istringstream readme(read_text(LYAPKIT_SOURCE_DIR "/README.md"));
  const std::regex line(R"(^    build/bin/lyapkit ([^#]*?)\s*(#.*)?$)");
  std::vector<Example> examples;
  std::smatch m;
  for (std::string text; std::getline(readme, text);)
    if (std::regex_match(text, m, line))
      examples.push_back({m[1].str(), m[2].str().find("fails") != std::string::npos});
  return examples;
}

TEST(ReadmeExamples, EveryExampleRunsAsDocumented) {
  const std::vector<Example> examples = readme_examples();
  ASSERT_GE(examples.size(), 8u);  // the Examples block was found
  for (const Example& e : examples) {
    const RunResult r = run_lyapkit(e.args);
    if (e.fails) {
      EXPECT_NE(r.status, 0) << e.args;
      EXPECT_EQ(line_count(r.err), 1) << e.args << ": " << r.err;
    } else {
      EXPECT_EQ(r.status, 0) << e.args << "\n" << r.err;
      EXPECT_FALSE(r.out.empty()) << e.args;
    }
  }
}

}  // namespace
