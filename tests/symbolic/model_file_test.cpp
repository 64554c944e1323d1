#include "symbolic/model/model_file.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/poly/multi_index.h"
#include "lib/units.h"
#include "tests/expect_error.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

constexpr double kBuiltInTolerance = 1e-9;  // the issue's bar for models/gfl.toml
// GiNaC evaluates the derived values in 17 digits, lyapkit's model in doubles.
void expect_relative(double got, double want, double tolerance, const char* what) {
  EXPECT_NEAR(got, want, tolerance * std::max(1.0, std::abs(want))) << what;
}

const std::vector<Stage> kStages = {Stage::kPreFault, Stage::kFault, Stage::kPostFault};

TEST(ModelFile, GflFileGivesTheBuiltInNumbers) {
  for (double rf : {3.0, 1.0, 0.1}) {
    const GflModel model = test::model_with_rf(rf);
    const ModelFile file = ModelFile::load(model_path("gfl"), {fmt::format("Rf_ohm={}", rf)});
    ASSERT_EQ(file.dimension(), 2);
    EXPECT_DOUBLE_EQ(*file.stage(Stage::kPreFault).states()[0].period, 2 * kPi);
    for (Stage s : kStages) {
      const StageModel& want = model.stage(s);
      const System& got = file.stage(s);
      expect_relative(got.value_of("Pm"), want.Pm, kBuiltInTolerance, "Pm");
      expect_relative(got.value_of("Pe"), want.Pe, kBuiltInTolerance, "Pe");
      expect_relative(got.value_of("D"), want.D, kBuiltInTolerance, "D");
      expect_relative(got.value_of("theta1"), want.theta1, kBuiltInTolerance, "theta1");
      expect_relative(got.value_of("Zeq2"), want.Zeq2, kBuiltInTolerance, "Zeq2");
      for (double delta = -3.0; delta <= 3.0; delta += 0.5)
        for (double omega : {-40.0, 0.0, 25.0}) {
          const Eigen::VectorXd f = got.rhs(Eigen::Vector2d(delta, omega));
          const Eigen::Vector2d w = want.rhs({delta, omega});
          expect_relative(f[0], w[0], kBuiltInTolerance, "ddelta/dt");
          expect_relative(f[1], w[1], kBuiltInTolerance, "domega/dt");
          const Eigen::MatrixXd j = got.jacobian(Eigen::Vector2d(delta, omega));
          const Eigen::Matrix2d jw = want.jacobian({delta, omega});
          for (int k = 0; k < 4; ++k) expect_relative(j(k), jw(k), kBuiltInTolerance, "jacobian");
          for (Stage to : kStages) {
            if (to == s) continue;
            const Eigen::VectorXd x = file.scenario().jump(Eigen::Vector2d(delta, omega), s, to);
            EXPECT_EQ(x[0], delta);
            expect_relative(x[1], model.jump(delta, omega, s, to), kBuiltInTolerance, "jump");
          }
        }
    }
    const FaultScenario& scenario = file.scenario();
    expect_relative(scenario.post_fault_equilibrium()[0], model.sep_delta(), kBuiltInTolerance,
                    "SEP");
    EXPECT_NEAR(scenario.post_fault_equilibrium()[1], 0.0, kBuiltInTolerance);
    const auto uep = newton_equilibrium(file.stage(Stage::kPostFault),
                                        Eigen::Vector2d(model.uep_delta() + 0.2, 0.0));
    ASSERT_TRUE(uep.has_value());
    expect_relative((*uep)[0], model.uep_delta(), kBuiltInTolerance, "UEP");
    expect_relative(scenario.fault_start()[1], model.fault_start()[1], kBuiltInTolerance,
                    "fault start omega");
  }
}

TEST(ModelFile, SmibSepIsAsinOfPmOverPmax) {
  const ModelFile file = ModelFile::load(model_path("smib"));
  const double pm = 0.9, pmax = 2.0, d = 0.15, m = 0.1;  // the file's parameters
  EXPECT_NEAR(file.scenario().post_fault_equilibrium()[0], std::asin(pm / pmax), 1e-12);
  EXPECT_TRUE(file.scenario().has_fault());
  EXPECT_FALSE(file.scenario().has_jump());
  EXPECT_EQ(file.stage(Stage::kFault).value_of("Pmax"), 0.4);
  EXPECT_EQ(file.stage(Stage::kPostFault).value_of("Pmax"), 2.0);
  const Eigen::Vector2d x(0.7, -1.3);
  const Eigen::VectorXd f = file.stage(Stage::kPreFault).rhs(Eigen::VectorXd(x));
  EXPECT_DOUBLE_EQ(f[0], -1.3);
  EXPECT_NEAR(f[1], (pm - pmax * std::sin(0.7) + d * 1.3) / m, 1e-12);
  // An override moves the SEP.
  const ModelFile lighter = ModelFile::load(model_path("smib"), {"Pm=0.5"});
  EXPECT_NEAR(lighter.scenario().post_fault_equilibrium()[0], std::asin(0.5 / pmax), 1e-12);
}

TEST(ModelFile, VanDerPolLinearisationAndNoFault) {
  const ModelFile file = ModelFile::load(model_path("vanderpol"));
  EXPECT_FALSE(file.scenario().has_fault());
  EXPECT_THROW(file.stage(Stage::kFault), Error);
  EXPECT_THROW(file.scenario().fault_start(), Error);
  EXPECT_TRUE(file.scenario().post_fault_equilibrium().isZero());
  Eigen::Matrix2d want;  // d/dx of (−x2, x1 − (1 − x1²) x2) at 0
  want << 0, -1, 1, -1;
  EXPECT_EQ(file.stage(Stage::kPostFault).jacobian(Eigen::Vector2d::Zero()), Eigen::MatrixXd(want));
  const Eigen::VectorXd f = file.stage(Stage::kPostFault).rhs(Eigen::Vector2d(0.5, 2.0));
  EXPECT_DOUBLE_EQ(f[0], -2.0);
  EXPECT_DOUBLE_EQ(f[1], 0.5 - (1 - 0.25) * 2.0);
}

// The LPF model by hand: U_cq(δ) = Zeq1 Ug sin(θ1 − δ) + Zeq2 Ic sin(θ2 + φ_I) from lyapkit's
// own GFL stage, ω' = K_p (U_cq − u_f)/T_f + K_i u_f, u_f' = (U_cq − u_f)/T_f.
Eigen::Vector3d lpf_rhs(const StageModel& s, double tf, const Eigen::Vector3d& x) {
  const double u = s.ucq(x[0]);
  return {x[1], s.Kp * (u - x[2]) / tf + s.Ki * x[2], (u - x[2]) / tf};
}

TEST(ModelFile, PllWithLowPassFilterMatchesAHandWrittenModel) {
  const ModelFile file = ModelFile::load(model_path("gfl_pll_lpf"));
  ASSERT_EQ(file.dimension(), 3);
  const GflModel model{Params{}};
  const double tf = 0.01;  // the file's T_f
  const Eigen::VectorXd sep = file.scenario().post_fault_equilibrium();
  expect_relative(sep[0], model.sep_delta(), kBuiltInTolerance, "SEP delta");
  EXPECT_NEAR(sep[1], 0.0, kBuiltInTolerance);
  EXPECT_NEAR(sep[2], 0.0, kBuiltInTolerance);
  EXPECT_FALSE(file.scenario().has_jump());
  for (Stage s : kStages)
    for (double d = -2.0; d <= 2.0; d += 1.0)
      for (double w : {-10.0, 5.0})
        for (double u : {-0.2, 0.1}) {
          const Eigen::Vector3d x(d, w, u);
          const Eigen::VectorXd got = file.stage(s).rhs(Eigen::VectorXd(x));
          const Eigen::Vector3d want = lpf_rhs(model.stage(s), tf, x);
          for (int i = 0; i < 3; ++i) expect_relative(got[i], want[i], kBuiltInTolerance, "rhs");
        }
}

// The one-axis machine by hand (Sauer & Pai): I_d, I_q from the network, P_e = E'q I_q +
// (X_q − X'_d) I_d I_q, V_t = |(X_q I_q, E'q − X'_d I_d)|.
Eigen::Vector4d one_axis_rhs(double v, const Eigen::Vector4d& x) {
  const double pm = 0.8, xd = 1.6, xq = 1.55, xdp = 0.32, xe = 0.4, td0 = 6.0, m = 0.0159, d = 0.05,
               ka = 20.0, ta = 0.2, vref = 1.05;
  const double id = (x[2] - v * std::cos(x[0])) / (xdp + xe), iq = v * std::sin(x[0]) / (xq + xe);
  const double pe = x[2] * iq + (xq - xdp) * id * iq;
  const double vt = std::hypot(xq * iq, x[2] - xdp * id);
  return {x[1], (pm - pe - d * x[1]) / m, (x[3] - x[2] - (xd - xdp) * id) / td0,
          (ka * (vref - vt) - x[3]) / ta};
}

TEST(ModelFile, OneAxisMachineMatchesAHandWrittenModel) {
  const ModelFile file = ModelFile::load(model_path("smib_one_axis"));
  ASSERT_EQ(file.dimension(), 4);
  const Eigen::VectorXd sep = file.scenario().post_fault_equilibrium();
  const Eigen::Vector4d residual = one_axis_rhs(1.0, Eigen::Vector4d(sep));
  EXPECT_LT(residual.lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_GT(sep[0], 0.0);
  EXPECT_LT(sep[0], kPi / 2);
  for (double d : {0.3, 1.1})
    for (double eq : {0.9, 1.2})
      for (Stage s : kStages) {
        const Eigen::Vector4d x(d, 2.0, eq, 1.7);
        const Eigen::VectorXd got = file.stage(s).rhs(Eigen::VectorXd(x));
        const Eigen::Vector4d want = one_axis_rhs(s == Stage::kFault ? 0.3 : 1.0, x);
        for (int i = 0; i < 4; ++i) expect_relative(got[i], want[i], 1e-12, "rhs");
      }
}

TEST(ModelFile, TapeAgreesWithGinacEvalf) {
  for (const char* name : {"gfl", "gfl_pll_lpf", "smib_one_axis"}) {
    const ModelFile file = ModelFile::load(model_path(name));
    const auto& system = static_cast<const ExpressionSystem&>(file.stage(Stage::kFault));
    for (int k = 0; k < 20; ++k) {
      Eigen::VectorXd x(file.dimension());
      for (int i = 0; i < x.size(); ++i) x[i] = std::sin(1.7 * k + 2.3 * i + 0.4) * (1 + i);
      const Eigen::VectorXd tape = system.rhs(x), reference = system.rhs_by_evalf(x);
      for (int i = 0; i < x.size(); ++i)
        expect_relative(tape[i], reference[i], 1e-13, name);  // roundoff of a few operations
    }
  }
}

// A bad file: message "FILE:LINE: KEY: ..." containing `says`.
struct BadCase {
  const char* what;
  std::string text;
  std::string location;  // "LINE: KEY"
  std::string says;
};

// The error ModelFile gives for c.text, checked to start with the file and c.location and to
// say c.says; none (and a failure) when the text is accepted.
std::optional<std::string> refusal(const BadCase& c) {
  try {
    ModelFile::from_spec(parse_model_spec(c.text, "bad.toml"));
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.toml:" + c.location, 0), 0u) << c.what << ": " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.what << ": " << message;
    return message;
  }
  ADD_FAILURE() << c.what << ": no error";
  return std::nullopt;
}

constexpr const char* kSmibHead = R"(states = ["delta", "omega"]
[parameters]
Pm = 0.9
Pmax = 2.0
)";

TEST(ModelFile, BadFilesNameFileLineAndKey) {
  const std::vector<BadCase> cases = {
      {"unknown symbol",
       std::string(kSmibHead) + "[dynamics]\ndelta = \"omega\"\nomega = \"Pm - Pmx*sin(delta)\"\n",
       "7: dynamics.omega", "unknown symbol 'Pmx'"},
      {"missing equation", std::string(kSmibHead) + "[dynamics]\ndelta = \"omega\"\n",
       "5: dynamics", "wrong number of equations"},
      {"extra equation",
       std::string(kSmibHead) +
           "[dynamics]\ndelta = \"omega\"\nomega = \"-delta\"\ntheta = \"1\"\n",
       "8: dynamics.theta", "wrong number of equations"},
      {"stage sets an unknown parameter",
       std::string(kSmibHead) + "[dynamics]\ndelta = \"omega\"\nomega = \"Pm - Pmax*sin(delta) - "
                                "omega\"\n[fault]\nPmac = 0.4\n",
       "9: fault.Pmac", "not a parameter"},
      {"no equilibrium",
       std::string(kSmibHead) +
           "[dynamics]\ndelta = \"omega\"\nomega = \"3*Pm - Pmax*sin(delta) - omega\"\n",
       "5: dynamics", "no equilibrium found"},
      {"not Hurwitz",
       std::string(kSmibHead) +
           "[dynamics]\ndelta = \"omega\"\nomega = \"Pm - Pmax*sin(delta) + omega\"\n",
       "5: dynamics", "not Hurwitz"},
      {"TOML syntax", "states = [\"x\"\n", "1: TOML", "syntax"},
      {"unknown top-level key", "states = [\"x\"]\nstate = 1\n[dynamics]\nx = \"-x\"\n", "2: state",
       "unknown key"},
      {"unsupported function", "states = [\"x\"]\n[dynamics]\nx = \"-x + zeta(x)\"\n",
       "3: dynamics.x", "not supported"},
      {"parameter is a string",
       "states = [\"x\"]\n[parameters]\na = \"1\"\n[dynamics]\nx = \"-a*x\"\n", "3: parameters.a",
       "finite number"},
      {"division by zero", "states = [\"x\"]\n[parameters]\nM = 0.0\n[dynamics]\nx = \"-x/M\"\n",
       "5: dynamics.x", "cannot evaluate"},
      {"derived not real",
       "states = [\"x\"]\n[parameters]\na = -1.0\n[derived]\nb = \"log(a)\"\n[dynamics]\nx = "
       "\"-b*x\"\n",
       "5: derived.b", "not a real number"},
  };
  for (const auto& c : cases) refusal(c);
}

// One state x' = F: a file whose only formula is F.
std::string one_state(const std::string& f) {
  return "states = [\"x\"]\n[parameters]\na = 2.0\n[dynamics]\nx = \"" + f + "\"\n";
}

std::string repeated(const std::string& text, int times) {
  std::string out;
  for (int k = 0; k < times; ++k) out += text;
  return out;
}

// Issue 22: every limit is checked before GiNaC sees the text, and each refusal names the file,
// the line and the key.
TEST(ModelFile, LimitsAreCheckedBeforeAnyWork) {
  std::string many_states = "states = [";
  for (int i = 0; i <= kMaxStates; ++i) many_states += fmt::format("{}\"x{}\"", i ? ", " : "", i);
  many_states += "]\n[dynamics]\n";
  for (int i = 0; i <= kMaxStates; ++i) many_states += fmt::format("x{0} = \"-x{0}\"\n", i);
  const std::string deep = repeated("(", 200) + "-x" + repeated(")", 200);
  std::vector<BadCase> cases = {
      {"one state more than the polynomials take", many_states, "1: states",
       fmt::format("{} states; a model has at most {}", kMaxStates + 1, kMaxStates)},
      {"a derived value beyond CLN's floats",
       "states = [\"x\"]\n[derived]\nb = \"exp(exp(exp(10)))\"\n[dynamics]\nx = \"-b*x\"\n",
       "3: derived.b", "not a real number"},
      {"a parameter that is subnormal (CLN: floating point underflow)",
       "states = [\"x\"]\n[parameters]\nM = 1e-308\n[dynamics]\nx = \"-x/M\"\n", "3: parameters.M",
       "normal double"},
      {"a tiny period", "states = [\"x\"]\nperiodic = { x = 1e-300 }\n[dynamics]\nx = \"-x\"\n",
       "2: periodic.x", "period must be in [1e-06, 1e+06]"},
      {"a huge period", "states = [\"x\"]\nperiodic = { x = 1e308 }\n[dynamics]\nx = \"-x\"\n",
       "2: periodic.x", "period must be in [1e-06, 1e+06]"},
      {"a name beyond 63 characters",
       "states = [\"" + std::string(64, 'x') + "\"]\n[dynamics]\n" + std::string(64, 'x') +
           " = \"-1\"\n",
       "1: states", "a name has at most 63"},
      {"a name of 100 000 characters (std::regex overflowed the stack)",
       "states = [\"x\"]\n[parameters]\n" + std::string(100000, 'k') +
           " = 1.0\n[dynamics]\nx = \"-x\"\n",
       "3: parameters.kkkk", "a name has at most 63"},
      {"a name GiNaC cannot read", "states = [\"_x\"]\n[dynamics]\n_x = \"-_x\"\n", "1: states",
       "is not a name"},
      {"a description of two lines",
       "description = \"a\\nb\"\nstates = [\"x\"]\n[dynamics]\nx = \"-x\"\n", "1: description",
       "one line of text"},
      {"a unit with a control character",
       "states = [\"x\"]\nunits = [\"rad\\u0007\"]\n[dynamics]\nx = \"-x\"\n", "2: units",
       "one line of text"},
      {"a key with a newline is quoted on one line",
       "states = [\"x\"]\n[dynamics]\nx = \"-x\"\n\"y\\nz\" = \"1\"\n", "4: dynamics.y\\x0az",
       "is not a state"},
  };
  // One state x' = FORMULA (one_state): each refusal names line 5, dynamics.x.
  const struct {
    const char* what;
    std::string formula;
    const char* says;
  } formulas[] = {
      {"200 nested parentheses", deep, "nested deeper than 100"},
      {"200 unary minus signs", repeated("-", 201) + "x", "nested deeper than 100"},
      {"an exponent beyond 100", "x^101 - x", "at most 100"},
      {"an exact number of more than 1000 digits", "(10^100)^11*0 - x", "more than 1000 digits"},
      {"a subnormal literal", "1e-310*x - x", "normal double"},
      {"a sign after '*' (GiNaC reads 2*-x+1 as 2 - 2x)", "2*-x+1", "a sign right after '*'"},
      {"a sign after '^' (GiNaC reads x^-1*a as x^(-a))", "-x^-1*a", "a sign right after '^'"},
      {"a^b^c", "-x^2^3", "a^b^c"},
      {"pow evades the exponent rule", "pow(10, 100) - x", "function 'pow' is not supported"},
      {"atan2 with one argument", "atan2(x) - x", "atan2 takes 2 arguments, got 1"},
      {"a character outside the grammar", "-x # a comment", "unexpected '#'"},
      {"8000 nested parentheses (GiNaC's parser overflowed the stack)",
       repeated("(", 8000) + "-x" + repeated(")", 8000), "characters; a formula has at most 10000"},
      {"a power tower in the exponent (GMP ran out of memory)", "0*10^(10^10) - x",
       "an exponent is a number, a name or"},
      {"a literal CLN would compute digit by digit", "1e1000000000*0 - x",
       "beyond the range of a double"},
      {"a sign after an operator (GiNaC reads x - -x + x as x)", "x - -x + x",
       "a sign right after '-'"},
      {"abs (its derivative needs conjugate)", "-abs(x)*x - x",
       "function 'abs' is not supported: it has no derivative"},
      {"a function GiNaC computes exactly", "factorial(100000) - x",
       "function 'factorial' is not supported"},
      {"a NUL byte", "-x\\u0000 + 10^(10^10)", "at character 3: unexpected '\\x00'"},
      // GiNaC's evalf beyond CLN's float range gave these the values 1 and 0 (and "a derived
      // value beyond CLN's floats" above 1), silently.
      {"a constant beyond CLN's floats", "x^2*exp(exp(exp(10))) - x",
       "not a real number of a double's range"},
      {"a part beyond a double", "sinh(exp(exp(10)))*x^2 - x",
       "not a real number of a double's range"},
  };
  for (const auto& f : formulas) {
    cases.push_back({f.what, one_state(f.formula), "5: dynamics.x", f.says});
  }
  for (const auto& c : cases) {
    const std::optional<std::string> message = refusal(c);
    if (!message) continue;
    EXPECT_EQ(message->find('\n'), std::string::npos) << c.what << ": " << *message;
    EXPECT_LT(message->size(), 400u) << c.what << ": " << *message;
  }
}

// Formulas at the limits, and the forms the limits leave, read as GiNaC reads them: the text
// check refuses, it never changes a formula.
TEST(ModelFile, FormulasWithinTheLimitsKeepTheirValue) {
  const auto rhs = [](const std::string& f, double x) {
    const ModelFile file = ModelFile::from_spec(parse_model_spec(one_state(f), "ok.toml"));
    return file.stage(Stage::kPostFault).rhs(Eigen::VectorXd::Constant(1, x))[0];
  };
  const double x = 0.3, a = 2.0;  // a: the parameter of one_state
  EXPECT_DOUBLE_EQ(rhs(repeated("(", 99) + "-x" + repeated(")", 99), x), -x);
  EXPECT_DOUBLE_EQ(rhs("-(x) - x^(-1)*x^2 + x^(1/2)*x^(1/2) - x", x), -x - x + x - x);
  EXPECT_DOUBLE_EQ(rhs("-x^100*0 - x^a + x^2 - a*x", x), -std::pow(x, a) + x * x - a * x);
  EXPECT_NEAR(rhs("-atan2(x, 1) + tanh(0) - sqrt(1 + x^2) + 1", x),
              -std::atan(x) - std::sqrt(1 + x * x) + 1, 1e-15);
  EXPECT_DOUBLE_EQ(rhs("2.5e-3*x - 1.5*x", x), 2.5e-3 * x - 1.5 * x);
  EXPECT_DOUBLE_EQ(rhs("x + -2*x + -x^2 + x^2 - x", x), -2 * x);  // a sign after '+' keeps it
}

// A non-hyperbolic equilibrium is refused although Newton stops near it with a Hurwitz-looking
// linearisation (issue 22: x' = -x^3 gave eigenvalue -2.44e-08, "Hurwitz"; smib at P_m = P_max
// gave c = -4.5e14).
TEST(ModelFile, NonHyperbolicEquilibriaAreRefused) {
  const std::string cubic =
      "states = [\"x\", \"y\"]\n[dynamics]\nx = \"-x^3\"\ny = \"-y\"\n[equilibrium]\nx = 0.1\n"
      "y = 0.0\n";
  test::expect_error([&] { ModelFile::from_spec(parse_model_spec(cubic, "cubic.toml")); },
                     "cubic.toml:5: equilibrium: the equilibrium (");
  test::expect_error([&] { ModelFile::from_spec(parse_model_spec(cubic, "cubic.toml")); },
                     "is not hyperbolic");
  test::expect_error([&] { ModelFile::load(model_path("smib"), {"Pm=2.0"}); },
                     "smib.toml:18: equilibrium: the equilibrium (1.57");
  // Close to the saddle-node, but hyperbolic: accepted, at the SEP asin(P_m/P_max).
  const ModelFile near = ModelFile::load(model_path("smib"), {"Pm=1.99"});
  EXPECT_NEAR(near.scenario().post_fault_equilibrium()[0], std::asin(1.99 / 2.0), 1e-12);
  // Stiff, eigenvalues -1e5 and -5 at the origin: each is far from the axis for its size.
  const std::string stiff =
      "states = [\"x\", \"y\"]\n[dynamics]\nx = \"-100000*x + y^2\"\ny = \"-5*y + x*y\"\n";
  const ModelFile s = ModelFile::from_spec(parse_model_spec(stiff, "stiff.toml"));
  EXPECT_EQ(s.scenario().post_fault_equilibrium().norm(), 0.0);
  // d/dx x^(1/3) is infinite at the equilibrium 0: named as such, not as an eigenvalue.
  const std::string cusp = "states = [\"x\"]\n[dynamics]\nx = \"-x + (x + 0.0)^(1/3)\"\n";
  test::expect_error([&] { ModelFile::from_spec(parse_model_spec(cusp, "cusp.toml")); },
                     "cusp.toml:2: dynamics: the linearisation of the");
}

TEST(ModelFile, MissingFileAndBadOverrideAreErrors) {
  EXPECT_THROW(ModelFile::load("/nonexistent/model.toml"), Error);
  EXPECT_THROW(ModelFile::load(model_path("smib"), {"Pq=1"}), Error);
  EXPECT_THROW(ModelFile::load(model_path("smib"), {"Pm=abc"}), Error);
  EXPECT_THROW(ModelFile::load(model_path("smib"), {"Pm"}), Error);
  test::expect_error([] { ModelFile::load(model_path("smib"), {"M=1e-308"}); },
                     "override 'M=1e-308' must be KEY=VALUE with VALUE a finite number");
  test::expect_error([] { ModelFile::load(model_path("smib"), {"Pm=0x1"}); }, "override 'Pm=0x1'");
}

}  // namespace
}  // namespace lyapkit
