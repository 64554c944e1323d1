// The library owns its contract (issue 10, §5): every public entry point of solvers/ and
// symbolic/ validates its options before any work, so 0, −1 and NaN in any numeric field
// return an Error naming the function and the field, never a hang or an abort. Each row sets
// one field and calls one entry point; a value is left out only where it is valid by definition
// (the comment on the row says why). NaN is not an int: integer fields get 0 and −1.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/units.h"
#include "solvers/certify/certify.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/trm.h"
#include "solvers/flow/cct.h"
#include "solvers/flow/classify.h"
#include "solvers/flow/ecct.h"
#include "solvers/flow/integrator.h"
#include "solvers/gfl/ablm.h"
#include "solvers/gfl/reset_trigger.h"
#include "solvers/gfl/simulation.h"
#include "solvers/level/critical_level.h"
#include "solvers/level/lyapunov_check.h"
#include "solvers/methods/atrm.h"
#include "solvers/methods/phi_tuning.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/network/case_file.h"
#include "solvers/network/multi_machine.h"
#include "solvers/network/study.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"
#include "tests/expect_error.h"
#include "tests/flow_fixtures.h"
#include "tests/taylor_formulas.h"

namespace lyapkit {
namespace {

using test::taylor_from_strings;

const double kNaN = std::nan("");
const std::vector<double> kAll = {0.0, -1.0, kNaN};
const std::vector<double> kInts = {0.0, -1.0};
const std::vector<double> kNegativeNaN = {-1.0, kNaN};

// Sets the field to each value in turn and expects an Error containing `fragment`.
void rejects(const std::string& fragment, const std::function<void(double)>& call,
             const std::vector<double>& values = kAll) {
  for (double v : values) {
    SCOPED_TRACE(fragment + " = " + std::to_string(v));
    test::expect_error([&] { call(v); }, fragment);
  }
}

const GflModel& model() {
  static const GflModel m{Params{}};
  return m;
}
const StageModel& post() { return model().stage(Stage::kPostFault); }

// V = x1² + 0.02 x2², positive definite (shifted coordinates).
Polynomial2 quadratic() {
  Polynomial2 V(2);
  V.at(2, 0) = 1.0;
  V.at(0, 2) = 0.02;
  return V;
}

TEST(EntryPointContract, Integrate) {
  const test::FieldSystem f([](const Vec2& x) { return Vec2(-x); });
  const auto with = [&](double OdeOptions::*field) {
    return [&f, field](double v) {
      OdeOptions o;
      o.*field = v;
      integrate(f, Vec2(1, 0), 0.0, 1.0, o);
    };
  };
  rejects("integrate: ode.rtol", with(&OdeOptions::rtol));
  rejects("integrate: ode.atol", with(&OdeOptions::atol));
  rejects("integrate: ode.max_step", with(&OdeOptions::max_step));
  rejects("integrate: ode.first_step", with(&OdeOptions::first_step));
  rejects("integrate: ode.event_tol", with(&OdeOptions::event_tol));
  rejects("t_end", [&](double t_end) { integrate(f, Vec2(1, 0), 0.0, t_end, {}); });
  // A positive step bound below kMinOdeMaxStep is refused too.
  rejects("integrate: ode.max_step must be a finite number >= 1e-06 s", with(&OdeOptions::max_step),
          {0.5 * kMinOdeMaxStep});
  // More steps of max_step than the budget: refused before any work.
  OdeOptions fine;
  fine.max_step = 1e-3;
  test::expect_error([&] { integrate(f, Vec2(1, 0), 0.0, 1e4, fine); }, "exceeds the budget");
  // Too stiff for an explicit method: the step budget ends the run (dopri5 is stable for
  // |λ h| < 3.3, so λ = −1e7 1/s needs 3e6 steps per second).
  const test::FieldSystem stiff([](const Vec2& x) { return Vec2(-1e7 * x); });
  test::expect_error([&] { integrate(stiff, Vec2(1, 0), 0.0, 1.0, {}); }, "too stiff");
}

TEST(EntryPointContract, Classify) {
  const Vec2 x0(model().sep_delta(), 1.0);
  const auto run = [&](const ClassifyOptions& o) { test::classify_post_fault(model(), x0, o); };
  rejects("classify: classify.t_max", [&](double v) {
    ClassifyOptions o;
    o.t_max = v;
    run(o);
  });
  rejects(
      "classify: classify.max_revolutions",
      [&](double v) {
        ClassifyOptions o;
        o.max_revolutions = static_cast<int>(v);
        run(o);
      },
      kInts);
  rejects("classify: classify.capture_radius", [&](double v) {
    ClassifyOptions o;
    o.capture_radius = v;
    run(o);
  });
  rejects("classify: ode.rtol", [&](double v) {
    ClassifyOptions o;
    o.ode.rtol = v;
    run(o);
  });
}

TEST(EntryPointContract, RealCct) {
  const auto with = [](const std::function<void(CctOptions&, double)>& set) {
    return [set](double v) {
      CctOptions o;
      set(o, v);
      real_cct(gfl_scenario(model()), o);
    };
  };
  rejects("cct: t_max", with([](CctOptions& o, double v) { o.t_max = v; }));
  rejects("cct: scan_step", with([](CctOptions& o, double v) { o.scan_step = v; }));
  rejects("cct: tolerance", with([](CctOptions& o, double v) { o.tolerance = v; }));
  rejects("cct: classify.t_max", with([](CctOptions& o, double v) { o.classify.t_max = v; }));
  rejects("cct: ode.max_step", with([](CctOptions& o, double v) { o.classify.ode.max_step = v; }));
}

TEST(EntryPointContract, EstimatedCctAndEcct) {
  const Polynomial2 V = quadratic();
  const auto with = [&](const std::function<void(EcctOptions&, double)>& set) {
    return [&V, set](double v) {
      EcctOptions o;
      set(o, v);
      ecct(gfl_scenario(model()), test::level_region(V, 0.5), o);
    };
  };
  rejects("ecct: t_max", with([](EcctOptions& o, double v) { o.t_max = v; }));
  rejects("ecct: ode.rtol", with([](EcctOptions& o, double v) { o.ode.rtol = v; }));
  rejects("ecct: ode.event_tol", with([](EcctOptions& o, double v) { o.ode.event_tol = v; }));
  rejects("cct: scan_step", with([](EcctOptions& o, double v) { o.cct.scan_step = v; }));
  rejects("ecct: critical level must be finite",
          [&](double c) { estimated_cct(gfl_scenario(model()), test::level_region(V, c)); },
          {kNaN});  // 0 and −1 are levels V never reaches from outside: a valid, empty estimate
}

// The ray options shared by critical_level, sublevel_area, level_crossing and sublevel_boundary.
void rejects_ray_options(const std::string& where,
                         const std::function<void(const CriticalLevelOptions&)>& call) {
  const auto with = [&](const std::function<void(CriticalLevelOptions&, double)>& set) {
    return [&call, set](double v) {
      CriticalLevelOptions o;
      set(o, v);
      call(o);
    };
  };
  rejects(where + ": rays", with([](CriticalLevelOptions& o, double v) { o.rays = int(v); }),
          kInts);
  rejects(where + ": verify_rays",
          with([](CriticalLevelOptions& o, double v) { o.verify_rays = int(v); }), kInts);
  // refine_starts = 0 is valid: no angle refinement, the best ray is the candidate.
  rejects(where + ": refine_starts",
          with([](CriticalLevelOptions& o, double v) { o.refine_starts = int(v); }), {-1.0});
  rejects(where + ": delta_max", with([](CriticalLevelOptions& o, double v) { o.delta_max = v; }));
  rejects(where + ": omega_max", with([](CriticalLevelOptions& o, double v) { o.omega_max = v; }));
  rejects(where + ": r_min", with([](CriticalLevelOptions& o, double v) { o.r_min = v; }));
  rejects(where + ": radial_growth",
          with([](CriticalLevelOptions& o, double v) { o.radial_growth = v; }));
  rejects(where + ": radial_resolution",
          with([](CriticalLevelOptions& o, double v) { o.radial_resolution = v; }));
  rejects(where + ": threads", with([](CriticalLevelOptions& o, double v) { o.threads = int(v); }),
          {0.0, -1.0, 65.0});
}

TEST(EntryPointContract, CriticalLevelSublevelAreaLevelCrossingAndBoundary) {
  const Polynomial V = graded(quadratic());
  const VectorField f = post_fault_field(gfl_scenario(model()));
  rejects_ray_options("critical_level",
                      [&](const CriticalLevelOptions& o) { critical_level(V, f, o); });
  rejects_ray_options("sublevel_area",
                      [&](const CriticalLevelOptions& o) { sublevel_area(V, 0.5, o); });
  rejects_ray_options("level_crossing",
                      [&](const CriticalLevelOptions& o) { level_crossing(V, 0.5, 0.0, o); });
  rejects_ray_options("sublevel_boundary",
                      [&](const CriticalLevelOptions& o) { sublevel_boundary(V, 0.5, o); });
}

TEST(EntryPointContract, LyapunovCheck) {
  const Polynomial2 V = quadratic();
  const ScalarField value = [&V](const Vec2& x) { return V.value(x[0], x[1]); };
  const auto with = [&](const std::function<void(LyapunovCheckOptions&, double)>& set) {
    return [&value, set](double v) {
      LyapunovCheckOptions o;
      set(o, v);
      lyapunov_violations(value, 0.5, post_fault_field(gfl_scenario(model())), o);
    };
  };
  rejects("lyapunov_check: delta_max", with([](auto& o, double v) { o.delta_max = v; }));
  rejects("lyapunov_check: omega_max", with([](auto& o, double v) { o.omega_max = v; }));
  rejects("lyapunov_check: samples", with([](auto& o, double v) { o.samples = int(v); }), kInts);
}

TEST(EntryPointContract, TaylorAndZubov) {
  rejects(
      "taylor_gfl: Taylor order",
      [](double v) { taylor_gfl(post(), model().sep_delta(), {static_cast<int>(v)}); }, kInts);
  // rational_tolerance = 0 is valid: numbers are rationalised exactly.
  rejects(
      "taylor_gfl: rational_tolerance",
      [](double v) {
        taylor_gfl(post(), model().sep_delta(), {15, v});
      },
      kNegativeNaN);
  rejects(
      "taylor_from_strings: Taylor order",
      [](double v) { taylor_from_strings("x2", "-x1 - x2", {static_cast<int>(v)}); }, kInts);
  const TaylorSystem system = taylor_gfl(post(), model().sep_delta(), {3});
  rejects(
      "zubov: degree",
      [&](double v) {
        ZubovOptions o;
        o.degree = static_cast<int>(v);
        zubov(system, o);
      },
      kInts);
  rejects("zubov: phi", [&](double v) {
    ZubovOptions o;
    o.degree = 4;
    o.q = {v, 0.0, 0.05};
    zubov(system, o);
  });
}

TEST(EntryPointContract, Ablm) {
  // Its one number is the SEP angle; 0 and −1 rad are not equilibria of the paper's system.
  ASSERT_GT(std::abs(std::remainder(model().sep_delta(), 2 * kPi)), 1e-3);
  ASSERT_GT(std::abs(std::remainder(model().sep_delta() + 1, 2 * kPi)), 1e-3);
  rejects("delta_s", [](double v) { AblmFunction(post(), v, AblmApproximation::kRay); });
}

TEST(EntryPointContract, BuildZubovLyapunovAndTunePhi) {
  rejects(
      "zubov: degree",
      [](double v) {
        ZubovLyapunovOptions o;
        o.degree = static_cast<int>(v);
        build_zubov_lyapunov(gfl_scenario(model()), o, "zubov");
      },
      kInts);
  rejects(
      "zubov: rays",
      [](double v) {
        ZubovLyapunovOptions o;
        o.level = CriticalLevelOptions{};
        o.level->rays = static_cast<int>(v);
        build_zubov_lyapunov(gfl_scenario(model()), o, "zubov");
      },
      kInts);
  const TaylorSystem system = taylor_gfl(post(), model().sep_delta(), {3});
  const auto with = [&](const std::function<void(PhiTuningOptions&, double)>& set) {
    return [&system, set](double v) {
      PhiTuningOptions o;
      set(o, v);
      tune_phi(system, post_fault_field(gfl_scenario(model())), {1, 0, 0.05}, o);
    };
  };
  rejects("tune-phi: degree", with([](auto& o, double v) { o.degree = int(v); }), kInts);
  rejects("tune-phi: max_evaluations", with([](auto& o, double v) { o.max_evaluations = int(v); }),
          kInts);
  rejects("tune-phi: level: r_min", with([](auto& o, double v) { o.level.r_min = v; }));
}

TEST(EntryPointContract, Atrm) {
  const auto with = [](const std::function<void(AtrmOptions&, double)>& set) {
    return [set](double v) {
      AtrmOptions o;
      set(o, v);
      atrm(gfl_scenario(model()), o);
    };
  };
  rejects("atrm: degrees", with([](auto& o, double v) { o.degrees = {int(v)}; }), kInts);
  rejects("atrm: k0", with([](auto& o, double v) { o.k0 = v; }));
  rejects("atrm: margin", with([](auto& o, double v) { o.margin = v; }));
  rejects("atrm: v0", with([](auto& o, double v) {
            o.v0 = {v, 0, 0.01};
            o.k0 = 0.8;
          }));
  rejects("atrm: t_first", with([](auto& o, double v) { o.t_first = v; }));
  rejects("atrm: growth", with([](auto& o, double v) { o.growth = v; }));
  rejects("atrm: t_max", with([](auto& o, double v) { o.t_max = v; }));
  rejects("atrm: t_tol", with([](auto& o, double v) { o.t_tol = v; }));
  rejects("atrm: search_level: rays", with([](auto& o, double v) { o.search_level.rays = int(v); }),
          kInts);
  rejects("atrm: final_level: radial_resolution", with([](auto& o, double v) {
            o.final_level = CriticalLevelOptions{};
            o.final_level->radial_resolution = v;
          }));
  rejects("atrm: ecct: t_max", with([](auto& o, double v) { o.ecct.t_max = v; }));
}

TEST(EntryPointContract, AtrmModelFile) {
  static const ModelFile smib =
      ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const auto with = [](const std::function<void(AtrmOptions&, double)>& set) {
    return [set](double v) {
      AtrmOptions o;
      set(o, v);
      atrm(smib.scenario(), o);
    };
  };
  rejects("atrm: degrees", with([](auto& o, double v) { o.degrees = {int(v)}; }), kInts);
  rejects("atrm: k0", with([](auto& o, double v) { o.k0 = v; }));
  rejects("atrm: margin", with([](auto& o, double v) { o.margin = v; }));
  rejects("atrm: v0", with([](auto& o, double v) {
            o.v0 = {v, 0, 0.01};
            o.k0 = 0.8;
          }));
  rejects("atrm: start_q", with([](auto& o, double v) { o.start_q = {v, 0, 0.05}; }));
  rejects("atrm: t_first", with([](auto& o, double v) { o.t_first = v; }));
  rejects("atrm: growth", with([](auto& o, double v) { o.growth = v; }));
  rejects("atrm: t_max", with([](auto& o, double v) { o.t_max = v; }));
  rejects("atrm: t_tol", with([](auto& o, double v) { o.t_tol = v; }));
  rejects("atrm: search_level: directions",
          with([](auto& o, double v) { o.search_level.directions = int(v); }), kInts);
  rejects("atrm: final_level: radial_resolution", with([](auto& o, double v) {
            o.final_level = CriticalLevelOptions::metric_rays();
            o.final_level->radial_resolution = v;
          }));
  rejects("atrm: ecct: t_max", with([](auto& o, double v) { o.ecct.t_max = v; }));
}

TEST(EntryPointContract, TrmOmegaCrAndLineLos) {
  const auto with = [](const std::function<void(TrmOptions&, double)>& set) {
    return [set](double v) {
      TrmOptions o;
      set(o, v);
      trm(gfl_scenario(model()), o);
    };
  };
  rejects("trm: delta_left", with([](auto& o, double v) { o.delta_left = v; }));
  rejects("trm: delta_right", with([](auto& o, double v) { o.delta_right = v; }));
  // omega_lo = −1 rad/s is a valid box bottom (the box must contain ω = 0).
  rejects("omega_lo", with([](auto& o, double v) { o.omega_lo = v; }), {0.0, kNaN});
  rejects("omega_hi", with([](auto& o, double v) { o.omega_hi = v; }));
  // A zero trace margin is valid: the manifolds are traced in the box itself.
  rejects("trm: trace_margin_delta", with([](auto& o, double v) { o.trace_margin_delta = v; }),
          kNegativeNaN);
  rejects("trm: trace_margin_omega", with([](auto& o, double v) { o.trace_margin_omega = v; }),
          kNegativeNaN);
  rejects("trm: epsilon", with([](auto& o, double v) { o.epsilon = v; }));
  rejects("trm: t_max", with([](auto& o, double v) { o.t_max = v; }));
  rejects("trm: equilibrium_radius", with([](auto& o, double v) { o.equilibrium_radius = v; }));
  rejects("trm: ode.max_step", with([](auto& o, double v) { o.ode.max_step = v; }));

  // A domain without traced curves: the options are refused before any line is looked at.
  const double sep = model().sep_delta();
  const Box box{sep - 1, sep + 1, -10, 10};
  const StabilityDomain domain(box, box, trm_dynamics(gfl_scenario(model())), {Vec2(sep + 2, 0)},
                               {});
  const auto scan = [&](const std::function<void(OmegaCrOptions&, double)>& set) {
    return [&domain, set](double v) {
      OmegaCrOptions o;
      set(o, v);
      omega_cr(domain, o);
    };
  };
  rejects("omega_cr: step", scan([](auto& o, double v) { o.step = v; }));
  // omega_top = 0 or −1 rad/s is a valid top line (inside the box).
  rejects("omega_cr: omega_top", scan([](auto& o, double v) { o.omega_top = v; }), {kNaN});
  rejects("omega_cr: los_tolerance", scan([](auto& o, double v) { o.los_tolerance = v; }));
  // zero_gap = 0 is valid: every LOS arc counts.
  rejects("omega_cr: zero_gap", scan([](auto& o, double v) { o.zero_gap = v; }), kNegativeNaN);
  rejects("omega_cr: refine_tol", scan([](auto& o, double v) { o.refine_tol = v; }));
  // ω = 0 and −1 rad/s are lines of the box; zero_gap = 0 is valid (above).
  rejects("line_los: omega", [&](double v) { line_los(domain, v); }, {kNaN});
  rejects(
      "line_los: zero_gap", [&](double v) { line_los(domain, 0.0, v); }, kNegativeNaN);
}

TEST(EntryPointContract, TrmOfAScenarioAndTheRegionArea) {
  const ModelFile smib = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const auto with = [&smib](const std::function<void(TrmOptions&, double)>& set) {
    return [&smib, set](double v) {
      TrmOptions o;
      set(o, v);
      trm(smib.scenario(), o);
    };
  };
  rejects("trm: delta_left", with([](auto& o, double v) { o.delta_left = v; }));
  rejects("trm: t_max", with([](auto& o, double v) { o.t_max = v; }));
  rejects("trm: ode.max_step", with([](auto& o, double v) { o.ode.max_step = v; }),
          {0.0, -1.0, kNaN, 0.5 * kMinOdeMaxStep});
  const Polynomial V = graded(quadratic());
  const auto area = [&V](const std::function<void(CriticalLevelOptions&, double)>& set) {
    return [&V, set](double v) {
      CriticalLevelOptions o = CriticalLevelOptions::metric_rays();
      set(o, v);
      sublevel_area(V, 1.0, o);
    };
  };
  rejects("radius", area([](auto& o, double v) { o.radius = v; }));
  rejects("radial_resolution", area([](auto& o, double v) { o.radial_resolution = v; }));
  rejects("verify_directions", area([](auto& o, double v) { o.verify_directions = int(v); }),
          kInts);
}

TEST(EntryPointContract, Simulate) {
  ZubovLyapunovOptions zo;
  zo.degree = 4;
  zo.arithmetic = Arithmetic::kDouble;
  const FaultScenario scenario = gfl_scenario(model());
  const ResetTrigger trigger =
      make_reset_trigger(scenario, build_zubov_lyapunov(scenario, zo, "simulate"));
  const auto with = [&](const std::function<void(SimulationOptions&, double)>& set) {
    return [&trigger, set](double v) {
      SimulationOptions o;
      set(o, v);
      simulate(model(), trigger, o);
    };
  };
  // fault_start = 0 is valid: the fault begins at once.
  rejects("simulate: fault_start", with([](auto& o, double v) { o.fault_start = v; }),
          kNegativeNaN);
  rejects("simulate: fault_duration", with([](auto& o, double v) { o.fault_duration = v; }));
  rejects("simulate: t_end", with([](auto& o, double v) { o.t_end = v; }));
  rejects("simulate: dt", with([](auto& o, double v) { o.dt = v; }));
  rejects("simulate: trace_interval", with([](auto& o, double v) { o.trace_interval = v; }));
  rejects("simulate: settle.window", with([](auto& o, double v) { o.settle.window = v; }));
  rejects("simulate: settle.omega_tol", with([](auto& o, double v) { o.settle.omega_tol = v; }));
  rejects("simulate: settle.delta_tol", with([](auto& o, double v) { o.settle.delta_tol = v; }));
  rejects("simulate: lvrt.u_threshold", with([](auto& o, double v) { o.lvrt.u_threshold = v; }));
  // lvrt.k_q = 0 is valid: no reactive current boost.
  rejects("simulate: lvrt.k_q", with([](auto& o, double v) { o.lvrt.k_q = v; }), kNegativeNaN);
  rejects("simulate: lvrt.i_max", with([](auto& o, double v) { o.lvrt.i_max = v; }));
  rejects("simulate: lvrt.id_ramp", with([](auto& o, double v) { o.lvrt.id_ramp = v; }));
  rejects("simulate: lvrt.t_measure", with([](auto& o, double v) { o.lvrt.t_measure = v; }));
}

TEST(EntryPointContract, Certify) {
  const Polynomial2 V = quadratic();
  const auto with = [&](const std::function<void(CertifyOptions&, double)>& set) {
    return [&V, set](double v) {
      CertifyOptions o;
      set(o, v);
      certify(gfl_scenario(model()), graded(V), 0.5, o);
    };
  };
  rejects("certify: level", with([](auto& o, double v) { o.level = v; }));
  rejects("certify: tolerance", with([](auto& o, double v) { o.tolerance = v; }));
  // max_raise = 0 is valid: no upward search.
  rejects("certify: max_raise", with([](auto& o, double v) { o.max_raise = v; }), kNegativeNaN);
  rejects("certify: max_depth", with([](auto& o, double v) { o.max_depth = int(v); }), kInts);
  rejects("certify: max_boxes", with([](auto& o, double v) { o.max_boxes = long(v); }), kInts);
  rejects("certify: max_failing", with([](auto& o, double v) { o.max_failing = int(v); }), kInts);
  rejects("certify: ecct: t_max", with([](auto& o, double v) { o.ecct.t_max = v; }));
  rejects("c_verified", [&](double c) { certify(gfl_scenario(model()), graded(V), c); });
}

TEST(EntryPointContract, NetworkStudyAndMultiMachine) {
  const PowerCase pc = read_matpower_case(LYAPKIT_SOURCE_DIR "/networks/wscc9.m");
  const auto study = [&](const std::function<void(StudyOptions&, double)>& set) {
    return [&pc, set](double v) {
      StudyOptions o;
      set(o, v);
      prepare_study(pc, o);
    };
  };
  rejects("network: converter.rating_mva",
          study([](auto& o, double v) { o.converter.rating_mva = v; }));
  rejects("network: converter.kp", study([](auto& o, double v) { o.converter.kp = v; }));
  rejects("network: converter.ki", study([](auto& o, double v) { o.converter.ki = v; }));
  rejects("network: converter.lvrt.t_measure",
          study([](auto& o, double v) { o.converter.lvrt.t_measure = v; }));
  rejects("network: machines.inertia_s",
          study([](auto& o, double v) { o.machines.inertia_s = v; }));
  rejects("network: machines.rating_mva",
          study([](auto& o, double v) { o.machines.rating_mva = v; }));
  rejects("network: machines.governor_lag_s",
          study([](auto& o, double v) { o.machines.governor_lag_s = v; }));
  const NetworkStudy prepared = prepare_study(pc, {});
  const auto run = [&](const std::function<void(MultiMachineOptions&, double)>& set) {
    return [&prepared, set](double v) {
      MultiMachineOptions o;
      set(o, v);
      simulate_multi_machine(prepared, o);
    };
  };
  // fault.start = 0 and reset.delay = 0 are valid: the fault, or the reset, at once.
  rejects("network: fault.start", run([](auto& o, double v) { o.fault.start = v; }), kNegativeNaN);
  rejects("network: fault.duration", run([](auto& o, double v) { o.fault.duration = v; }));
  rejects("network: fault.rf_ohm", run([](auto& o, double v) { o.fault.rf_ohm = v; }));
  rejects("network: reset.delay", run([](auto& o, double v) { o.reset.delay = v; }), kNegativeNaN);
  rejects("network: t_end", run([](auto& o, double v) { o.t_end = v; }));
  rejects("network: dt", run([](auto& o, double v) { o.dt = v; }));
  rejects("network: trace_interval", run([](auto& o, double v) { o.trace_interval = v; }));
  rejects("network: settle.window", run([](auto& o, double v) { o.settle.window = v; }));
  rejects("network: settle.angle_band", run([](auto& o, double v) { o.settle.angle_band = v; }));
}

}  // namespace
}  // namespace lyapkit
