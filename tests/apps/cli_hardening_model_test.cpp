// Hardening of model files (issue 22, items 3, 4, 5 and 8), each case as the issue ran it:
// every run ends within 60 s and 1 GB with a right answer or one clear stderr line naming the
// file, the line and the key (tests/apps/bounded_run.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/apps/bounded_run.h"

namespace {

using namespace lyapkit::test;

const std::string kSmib = read_text(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
const std::string kOmega = "omega = \"(Pm - Pmax*sin(delta) - D*omega)/M\"";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string repeated(const std::string& text, int times) {
  std::string out;
  for (int k = 0; k < times; ++k) out += text;
  return out;
}

// `--model 'FILE'` for `text` written to `name` in `dir`.
std::string model(const TempDir& dir, const std::string& name, const std::string& text) {
  write_text(dir.file(name), text);
  return "--model '" + dir.file(name).string() + "'";
}

TEST(CliHardeningModel, EveryCaseOfTheIssueEndsWithARightAnswerOrOneClearLine) {
  const TempDir dir;
  const std::string out = "--out '" + dir.file("v.h").string() + "'";
  // Item 4: "SIGSEGV in all seven commands" and GMP out of memory.
  const std::string deep =
      model(dir, "deep.toml",
            replaced(kSmib, kOmega,
                     "omega = \"" + repeated("(", 8000) + "-omega" + repeated(")", 8000) + "\""));
  const std::string minus = model(
      dir, "minus.toml", replaced(kSmib, kOmega, "omega = \"" + repeated("-", 10000) + "omega\""));
  const std::string nested =
      model(dir, "nested.toml",
            replaced(kSmib, kOmega,
                     "omega = \"" + repeated("(", 101) + "-omega" + repeated(")", 101) + "\""));
  const std::string power = model(
      dir, "power.toml",
      replaced(kSmib, kOmega, "omega = \"0*10^(10^10) + (Pm - Pmax*sin(delta) - D*omega)/M\""));
  std::string states, equations;
  for (int i = 0; i < 50; ++i) {
    states += (i ? ", \"x" : "\"x") + std::to_string(i) + "\"";
    equations += "x" + std::to_string(i) + " = \"-x" + std::to_string(i) + "\"\n";
  }
  const std::string fifty =
      model(dir, "fifty.toml", "states = [" + states + "]\n[dynamics]\n" + equations);
  // Item 5: non-hyperbolic equilibria and implausible periods.
  const std::string cubic = model(dir, "cubic.toml",
                                  "states = [\"x\", \"y\"]\n[dynamics]\nx = \"-x^3\"\ny = \"-y\"\n"
                                  "[equilibrium]\nx = 0.1\ny = 0.0\n");
  const std::string tiny_period = model(
      dir, "tiny_period.toml", replaced(kSmib, "delta = 6.283185307179586", "delta = 1e-300"));
  const std::string huge_period =
      model(dir, "huge_period.toml", replaced(kSmib, "delta = 6.283185307179586", "delta = 1e308"));
  // Item 8: errors that did not name the input.
  const std::string tiny_m = model(dir, "tiny_m.toml", replaced(kSmib, "M = 0.1 ", "M = 1e-308 "));
  const std::string abs =
      model(dir, "abs.toml",
            replaced(kSmib, kOmega, "omega = \"(Pm - Pmax*sin(delta) - D*abs(omega))/M\""));
  const std::string smib = "--model '" LYAPKIT_SOURCE_DIR "/models/smib.toml'";

  std::vector<HardeningCase> cases;
  const std::vector<std::string> commands = {
      "model", "zubov", "atrm", "cct", "sd", "certify", "codegen --method zubov " + out};
  for (const std::string& command : commands) {
    cases.push_back({command + " " + deep, "deep.toml:16: dynamics.omega: cannot parse"});
    cases.push_back({command + " " + minus, "minus.toml:16: dynamics.omega: cannot parse"});
    cases.push_back({command + " " + nested, "nested deeper than 100"});
    cases.push_back({command + " " + power, "power.toml:16: dynamics.omega: cannot parse"});
  }
  cases.insert(
      cases.end(),
      {
          {"cct " + fifty + " --json", "fifty.toml:1: states: 50 states; a model has at most 16"},
          {"sd " + fifty + " --json", "fifty.toml:1: states: 50 states"},
          {"model " + cubic, "cubic.toml:5: equilibrium: the equilibrium ("},
          {"zubov " + smib + " --set Pm=2.0", "smib.toml:18: equilibrium: the equilibrium (1.57"},
          {"zubov " + smib + " --set Pm=2.0", "is not hyperbolic"},
          {"cct " + tiny_period, "tiny_period.toml:6: periodic.delta: period must be in"},
          {"sd " + tiny_period, "tiny_period.toml:6: periodic.delta"},
          {"cct " + huge_period, "huge_period.toml:6: periodic.delta: period must be in"},
          {"model " + tiny_m, "tiny_m.toml:12: parameters.M: must be a finite number, 0 or"},
          {"model " + smib + " --set M=1e-308", "smib.toml:8: parameters: override 'M=1e-308'"},
          {"model " + abs, "abs.toml:16: dynamics.omega: cannot parse"},
          {"zubov " + abs, "function 'abs' is not supported"},
          // Close to P_m = P_max the SEP is hyperbolic: a right answer.
          {"model " + smib + " --set Pm=1.99 --json", ""},
      });
  for (const HardeningCase& c : cases) check_hardening_case(c);
}

// Item 3: a model file's text in the header's banner cannot inject code or break it.
TEST(CliHardeningModel, CodegenHeaderOfAHostileModelFileCompilesAndDeclaresNothingOfIt) {
  const TempDir dir;
  const std::string text =
      replaced(replaced(kSmib, "description = \"classical machine swing equation\"",
                        "description = \"a */ int injected = 1; /* b\""),
               "name = \"smib\"", "name = \"x */ #error /*\"");
  write_text(dir.file("hostile.toml"), text);
  for (const char* lang : {"c", "cpp"}) {
    const std::string header = dir.file(std::string("v_") + lang + ".h").string();
    const RunResult r = run_lyapkit("codegen --method zubov --uncertified --degree 6 --lang " +
                                    std::string(lang) + " --name v --model '" +
                                    dir.file("hostile.toml").string() + "' --out '" + header + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(read_text(header).find("a * / int injected = 1; / * b"), std::string::npos);
    // `injected` is free only if the header declares nothing of the description.
    write_text(
        dir.file("unit.c"),
        "#include \"" + header + "\"\ntypedef char injected;\nint main(void) { return 0; }\n");
    const RunResult cc = run_shell(
        std::string(lang[1] ? "g++ -std=c++17 -x c++" : "gcc -std=c99 -x c") +
        " -Wall -Wextra -Werror -pedantic -fsyntax-only '" + dir.file("unit.c").string() + "'");
    EXPECT_EQ(cc.status, 0) << lang << ": " << cc.err;
  }
}

}  // namespace
