// Issue 22: malformed model files through every command that takes --model. Each file is a
// mutation of a shipped model (models/smib.toml, vanderpol.toml, gfl_pll_lpf.toml) from the
// tables below: deep nesting, huge exponents, injected comment text, NaN/inf/subnormal/huge
// numbers, missing keys, wrong types, unknown functions, duplicate states, empty and binary
// files, very long lines, non-hyperbolic equilibria, ... Every run ends under a 2 GiB
// address-space and 60 s limit with no signal, a non-zero exit, nothing on stdout and one
// stderr line naming the file.
//
// CI time: every file goes through `lyapkit model` (the cheapest loader) and through one of
// the seven other commands in turn, so that each command sees more than 25 files (34 of the
// 238); each run is refused while the model loads, in about 40 ms (476 runs, 20 to 35 s on the
// shared 2-core machine). scripts/sanitize.sh leaves it out: an instrumented start takes 0.8 s.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "tests/apps/bounded_run.h"

namespace {

using namespace lyapkit::test;

// The limits for one run.
constexpr long kAddressSpaceKiB = 2L * 1024 * 1024;
constexpr int kRunSeconds = 60;

struct Mutant {
  std::string what;
  std::string text;
};

std::string shipped(const std::string& name) {
  return read_text(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

std::string repeated(const std::string& text, size_t times) {
  std::string out;
  for (size_t k = 0; k < times; ++k) out += text;
  return out;
}

// `base` with its one `from` replaced by `to`.
std::string replaced(const std::string& base, const std::string& from, const std::string& to) {
  const size_t at = base.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(base.find(from, at + 1), std::string::npos) << from;
  return at == std::string::npos ? base : base.substr(0, at) + to + base.substr(at + from.size());
}

// A TOML basic string holding `text`.
std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out + "\"";
}

// Formulas that must be refused, in a state S (and the parameter P where it needs one).
std::vector<std::pair<std::string, std::string>> bad_formulas() {
  return {
      {"101 nested parentheses", repeated("(", 101) + "S" + repeated(")", 101)},
      {"8000 nested parentheses", repeated("(", 8000) + "S" + repeated(")", 8000)},
      {"101 unary minus signs", repeated("-", 101) + "S"},
      {"10000 unary minus signs", repeated("-", 10000) + "S"},
      {"101 nested calls", repeated("sin(", 101) + "S" + repeated(")", 101)},
      {"a sum of 20000 characters", repeated("S + ", 5000) + "S"},
      {"a power tower", "0*10^(10^10) - S"},
      {"a huge exact power", "10^100000*0 - S"},
      {"a power of a power", "(10^100)^100*0 - S"},
      {"an exponent of 1000", "S^1000 - S"},
      {"a literal CLN reads digit by digit", "1e1000000000*0 - S"},
      {"a literal beyond double", "1e400*S"},
      {"a literal below double", "1e-400*S"},
      {"a subnormal literal", "1e-310*S"},
      {"a sign after '-'", "S - -S + S"},
      {"a sign after '*'", "2*-S + 1"},
      {"a sign after '^'", "-S^-1*P"},
      {"a^b^c", "-S^2^3"},
      {"abs", "-abs(S)*S - S"},
      {"zeta", "zeta(S) - S"},
      {"factorial", "factorial(100000) - S"},
      {"pow", "pow(10, 10^10) - S"},
      {"tgamma", "tgamma(S) - S"},
      {"Li2", "Li2(S) - S"},
      {"sin without an argument", "sin() - S"},
      {"atan2 with one argument", "atan2(S) - S"},
      {"sin with two arguments", "sin(S, S) - S"},
      {"a dangling operator", "S +"},
      {"an open parenthesis", "(S"},
      {"a closing parenthesis", "S)"},
      {"juxtaposition", "2S"},
      {"two points", "1..2*S"},
      {"two names", "S S"},
      {"an empty formula", ""},
      {"a comment", "-S # the rest"},
      {"a list", "{S}"},
      {"a complex constant", "I*S - S"},
      {"an unknown symbol", "-S + undefined_symbol"},
      {"a NUL byte", std::string("-S") + '\0'},
      {"a non-ASCII name", "-S + \xCF\x89"},
      {"division by zero", "1/0 - S"},
  };
}

// x_i' = -x_i for n states: well-posed but for its size.
std::string decoupled(int n) {
  std::string states, dynamics;
  for (int i = 0; i < n; ++i) {
    states += fmt::format("{}\"x{}\"", i ? ", " : "", i);
    dynamics += fmt::format("x{0} = \"-x{0}\"\n", i);
  }
  return "states = [" + states + "]\n[dynamics]\n" + dynamics;
}

std::vector<Mutant> mutants() {
  const std::string smib = shipped("smib"), vdp = shipped("vanderpol"),
                    lpf = shipped("gfl_pll_lpf");
  std::vector<Mutant> out;
  const auto add = [&](const std::string& what, const std::string& text) {
    out.push_back({what, text});
  };

  // Every bad formula in three places: a dynamics equation of two models and a derived value.
  for (const auto& [what, f] : bad_formulas()) {
    const auto in = [&](const std::string& s, const std::string& p) {
      std::string text = f;
      for (size_t at = text.find('S'); at != std::string::npos; at = text.find('S', at + s.size()))
        text.replace(at, 1, s);
      for (size_t at = text.find('P'); at != std::string::npos; at = text.find('P', at + p.size()))
        text.replace(at, 1, p);
      return toml_string(text);
    };
    add("smib omega: " + what, replaced(smib, "omega = \"(Pm - Pmax*sin(delta) - D*omega)/M\"",
                                        "omega = " + in("omega", "D")));
    add("vanderpol x1: " + what, replaced(vdp, "x1 = \"-x2\"", "x1 = " + in("x2", "mu")));
    add("gfl_pll_lpf derived Rf: " + what,
        replaced(lpf, "Rf = \"Rf_ohm/529\"", "Rf = " + in("Rf_ohm", "Ug")));
  }

  // Bad numbers and wrong types in every numeric slot of smib.
  const std::vector<std::string> slots = {"Pm = 0.9 ",  "D = 0.15 ",   "M = 0.1 ",
                                          "Pmax = 0.4", "delta = 0.5", "delta = 6.283185307179586"};
  const std::vector<std::string> values = {"nan",     "inf",  "-inf", "1e-308",
                                           "\"0.9\"", "true", "[1]"};
  for (const auto& slot : slots)
    for (const auto& v : values) {
      const std::string key = slot.substr(0, slot.find(" = "));
      add("smib " + slot + "-> " + v, replaced(smib, slot, key + " = " + v + " "));
    }

  // Implausible periods; equilibria that are not hyperbolic or not stable.
  for (const char* p : {"0.0", "-1.0", "1e-300", "1e-7", "1e308", "2e6"})
    add(std::string("smib period ") + p,
        replaced(smib, "delta = 6.283185307179586", std::string("delta = ") + p));
  add("smib at P_m = P_max (a saddle-node)", replaced(smib, "Pm = 0.9 ", "Pm = 2.0 "));
  add("smib without damping (a centre)", replaced(smib, "D = 0.15 ", "D = 0.0 "));
  add("smib with negative damping (unstable)", replaced(smib, "D = 0.15 ", "D = -0.15 "));
  add("smib beyond the transfer limit (no equilibrium)", replaced(smib, "Pm = 0.9 ", "Pm = 3.0 "));
  add("smib with M = 0 (division by zero)", replaced(smib, "M = 0.1 ", "M = 0.0 "));
  add("smib with M = 1e308 (not hyperbolic)", replaced(smib, "M = 0.1 ", "M = 1e308 "));
  add("x' = -x^3 (not hyperbolic)",
      "states = [\"x\", \"y\"]\n[dynamics]\nx = \"-x^3\"\ny = \"-y\"\n[equilibrium]\nx = 0.1\n"
      "y = 0.0\n");
  add("vanderpol forward in time (unstable)",
      replaced(vdp, "x2 = \"x1 - mu*(1 - x1^2)*x2\"", "x2 = \"-x1 + mu*(1 - x1^2)*x2\""));
  add("vanderpol with mu = 0 (a centre)", replaced(vdp, "mu = 1.0", "mu = 0.0"));

  // Injected comment text where it cannot be a name or one line of text.
  add("description with lines of code",
      replaced(smib, "description = \"classical machine swing equation\"",
               "description = " + toml_string("a */\n#error injected\n/* b")));
  add("name with a NUL",
      replaced(smib, "name = \"smib\"", "name = " + toml_string(std::string("x\0y", 3))));
  add("units with a carriage return",
      replaced(smib, "units = [\"rad\", \"rad/s\"]", "units = [\"rad\\r\\n#error\", \"rad/s\"]"));
  add("a state named with comment text",
      replaced(vdp, "states = [\"x1\", \"x2\"]", "states = [\"x1*/int injected;/*\", \"x2\"]"));
  add("a parameter named with comment text", replaced(vdp, "mu = 1.0", "\"mu*/int p;/*\" = 1.0"));

  // States, names and keys.
  for (int n : {17, 50}) add(fmt::format("{} states", n), decoupled(n));
  add("duplicate states", replaced(vdp, "states = [\"x1\", \"x2\"]", "states = [\"x1\", \"x1\"]"));
  add("a state that is also a parameter",
      replaced(vdp, "states = [\"x1\", \"x2\"]", "states = [\"x1\", \"mu\"]"));
  add("a reserved name", replaced(vdp, "states = [\"x1\", \"x2\"]", "states = [\"x1\", \"t\"]"));
  add("an old_ name", replaced(vdp, "mu = 1.0", "old_mu = 1.0"));
  add("a name starting with _", replaced(vdp, "mu = 1.0", "_mu = 1.0"));
  add("a name of 64 characters", replaced(vdp, "mu = 1.0", std::string(64, 'm') + " = 1.0"));
  add("a key of 100 000 characters",
      replaced(vdp, "mu = 1.0", std::string(100000, 'k') + " = 1.0"));
  add("an equation of 200 000 characters",
      replaced(vdp, "x1 = \"-x2\"", "x1 = \"-x2" + std::string(200000, ' ') + "\""));
  add("a file over 1 MiB", vdp + repeated("# padding padding padding padding padding\n", 30000));
  add("no states", replaced(vdp, "states = [\"x1\", \"x2\"]", ""));
  add("empty states", replaced(vdp, "states = [\"x1\", \"x2\"]", "states = []"));
  add("states as a string", replaced(vdp, "states = [\"x1\", \"x2\"]", "states = \"x1\""));
  add("states as numbers", replaced(vdp, "states = [\"x1\", \"x2\"]", "states = [1, 2]"));
  add("no dynamics",
      replaced(vdp, "[dynamics]\nx1 = \"-x2\"\nx2 = \"x1 - mu*(1 - x1^2)*x2\"\n", ""));
  add("dynamics as a string",
      replaced(vdp, "[dynamics]\nx1 = \"-x2\"\nx2 = \"x1 - mu*(1 - x1^2)*x2\"\n",
               "dynamics = \"-x2\"\n"));
  add("a missing equation", replaced(vdp, "x1 = \"-x2\"\n", ""));
  add("an extra equation", vdp + "x3 = \"-x1\"\n");
  add("an equation as a number", replaced(vdp, "x1 = \"-x2\"", "x1 = 1.0"));
  add("a number as a string", replaced(vdp, "mu = 1.0", "mu = \"1.0\""));
  add("name as a number", replaced(vdp, "name = \"vanderpol\"", "name = 3"));
  add("description as a boolean",
      replaced(vdp, "description = \"van der Pol oscillator in reversed time, mu = 1\"",
               "description = true"));
  add("units as a string", replaced(smib, "units = [\"rad\", \"rad/s\"]", "units = \"rad\""));
  add("one unit for two states",
      replaced(smib, "units = [\"rad\", \"rad/s\"]", "units = [\"rad\"]"));
  add("periodic as a number",
      replaced(smib, "periodic = { delta = 6.283185307179586 }", "periodic = 6.28"));
  add("a period of a state that is not one",
      replaced(smib, "periodic = { delta = 6.283185307179586 }", "periodic = { theta = 6.28 }"));
  add("fault as an array", replaced(smib, "[fault]\nPmax = 0.4", "fault = [1]"));
  add("a fault that sets an unknown parameter", replaced(smib, "Pmax = 0.4", "Pmx = 0.4"));
  add("an equilibrium of an unknown state",
      replaced(smib, "[equilibrium]\ndelta = 0.5", "[equilibrium]\ntheta = 0.5"));
  add("an unknown top-level key", "colour = \"red\"\n" + vdp);
  add("an unknown section", vdp + "[controller]\nKp = 1.0\n");
  add("a jump with an unknown symbol", smib + "[jump]\nomega = \"old_Pmx\"\n");
  add("a jump of an unknown state", smib + "[jump]\ntheta = \"omega\"\n");
  add("a derived value used before it is defined",
      replaced(lpf, "Rf = \"Rf_ohm/529\"", "Rf = \"Gl*529\""));
  add("a derived value that is not real",
      replaced(lpf, "Rf = \"Rf_ohm/529\"", "Rf = \"log(-Rf_ohm)\""));
  add("a derived value that is a parameter's name", lpf + "[derived]\nKp = \"1\"\n");

  // TOML syntax.
  add("an unclosed table header", replaced(vdp, "[parameters]", "[parameters"));
  add("a key without a value", replaced(vdp, "mu = 1.0", "mu ="));
  add("an unterminated string", replaced(vdp, "x1 = \"-x2\"", "x1 = \"-x2"));
  add("a duplicate key", replaced(vdp, "mu = 1.0", "mu = 1.0\nmu = 2.0"));
  add("a duplicate table", vdp + "[parameters]\nnu = 1.0\n");

  // Not text.
  add("an empty file", "");
  add("only blanks", " \n\t\n");
  add("only comments", "# nothing here\n# at all\n");
  std::mt19937 random(22);  // the number: a fixed seed, the same files every run
  for (int k = 0; k < 4; ++k) {
    std::string garbage(512 << k, '\0');
    for (char& c : garbage) c = static_cast<char>(random() & 0xFF);
    add(fmt::format("{} random bytes", garbage.size()), garbage);
  }
  add("NUL bytes", std::string(64, '\0'));
  add("invalid UTF-8 in a string", replaced(vdp, "name = \"vanderpol\"", "name = \"van\xFF\xFE\""));
  add("UTF-16 text", std::string("\xFF\xFE", 2) + "s\0t\0a\0t\0e\0s\0" + std::string(1, '\0'));
  add("a truncated file", vdp.substr(0, vdp.size() / 2));
  return out;
}

// The commands that take --model, `model` first (every file goes through it).
std::vector<std::string> commands(const TempDir& dir) {
  return {"model",    "zubov",
          "atrm",     "codegen --method zubov --out '" + dir.file("v.h").string() + "'",
          "cct",      "sd",
          "simulate", "certify"};
}

TEST(CliModelFuzz, MalformedModelFilesAreRefusedInOneLineNamingTheFile) {
  const TempDir dir;
  const std::vector<Mutant> files = mutants();
  ASSERT_GE(files.size(), 200u);
  const std::vector<std::string> command = commands(dir);
  std::map<std::string, int> seen;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string path = dir.file(fmt::format("m{:03}.toml", i)).string();
    write_text(path, files[i].text);
    const size_t others = command.size() - 1;
    for (size_t c : {size_t{0}, 1 + i % others}) {
      const std::string args = command[c] + " --model '" + path + "'";
      SCOPED_TRACE(files[i].what + ": lyapkit " + args);
      const BoundedRun b = run_lyapkit_bounded(args, kRunSeconds, kAddressSpaceKiB);
      ++seen[command[c]];
      ASSERT_FALSE(b.timed_out) << "did not end within " << kRunSeconds << " s";
      EXPECT_LE(b.max_rss_kib, kAddressSpaceKiB)
          << "peak memory " << b.max_rss_kib / 1024 << " MiB";
      EXPECT_GE(b.run.status, 1) << b.run.err;
      EXPECT_LT(b.run.status, 128) << "ended by a signal: " << b.run.err;
      EXPECT_EQ(b.run.out, "");
      EXPECT_EQ(line_count(b.run.err), 1) << b.run.err;
      EXPECT_EQ(b.run.err.rfind("lyapkit: ", 0), 0u) << b.run.err;
      EXPECT_NE(b.run.err.find(path), std::string::npos) << "names the file: " << b.run.err;
      for (const char* bad : {"unexpected error", "internal error", "Sanitizer", "runtime error"})
        EXPECT_EQ(b.run.err.find(bad), std::string::npos) << b.run.err;
    }
  }
  for (const auto& c : command) EXPECT_GE(seen[c], 25) << c;
}

}  // namespace
