// Every `build/bin/lyapkit ...` example in README.md's Examples block runs as documented:
// exit 0, or, where the line says "# fails", a non-zero exit with one stderr line; where it
// says "# prints:", the indented lines after it are exactly its output.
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

TEST(ReadmeExamples, PrintedOutputIsTheProgramsOutput) {
  std::istringstream readme(read_text(LYAPKIT_SOURCE_DIR "/README.md"));
  const std::regex command(R"(^    build/bin/lyapkit ([^#]*?)\s*# prints:$)");
  std::smatch m;
  int blocks = 0;
  for (std::string text; std::getline(readme, text);) {
    if (!std::regex_match(text, m, command)) continue;
    const std::string args = m[1].str();
    std::string shown;
    while (std::getline(readme, text) && text.rfind("    ", 0) == 0 &&
           text.rfind("    build/bin/lyapkit ", 0) != 0)
      shown += text.substr(4) + "\n";
    const RunResult r = run_lyapkit(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    EXPECT_EQ(r.out, shown) << args;
    ++blocks;
  }
  EXPECT_GE(blocks, 2);  // the "Models as data" examples were found
}

}  // namespace
