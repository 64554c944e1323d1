// The commands of SPEC §7 as Python functions: parse keyword arguments → call the library →
// build a Result whose fields are the CLI's --json fields (arrays as NumPy arrays). The GIL
// is released while the library computes.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>

#include "apps/python/interrupt.h"
#include "apps/python/result.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl_system.h"
#include "lib/paper_reference.h"
#include "lib/stopwatch.h"
#include "lib/units.h"
#include "solvers/atrm.h"
#include "solvers/cct.h"
#include "solvers/certified_evaluator.h"
#include "solvers/certify.h"
#include "solvers/certify_method.h"
#include "solvers/coverage.h"
#include "solvers/ecct.h"
#include "solvers/lyapunov_check.h"
#include "solvers/omega_cr.h"
#include "solvers/simulation.h"
#include "solvers/trm.h"
#include "solvers/zubov_assessment.h"
#include "solvers/zubov_lyapunov.h"
#include "symbolic/ablm.h"
#include "symbolic/evaluator_codegen.h"
#include "symbolic/model_file.h"

namespace lyapkit::python {

namespace {

using OptionalParams = std::optional<Params>;

// The model's parameters with a command's `rf` (ohm) applied, checked as the CLI's --rf is.
Params with_rf(const OptionalParams& params, const std::optional<double>& rf, const char* command) {
  Params p = params.value_or(Params{});
  if (rf) {
    check_param_range(param_info("Rf_ohm", command), *rf, fmt::format("{}: --rf", command));
    p.Rf_ohm = *rf;
  }
  return p;
}

// With model= (a model file), the built-in GFL model's options that were given are refused,
// as the CLI refuses them with --model.
void refuse_gfl_options(const char* command, const ModelFile& model,
                        std::initializer_list<std::pair<const char*, bool>> given) {
  for (const auto& [name, is_given] : given)
    if (is_given)
      throw Error(fmt::format(
          "{}: {} is an option of the built-in GFL model, not of model {} (set its parameters "
          "with ModelFile.load(path, ['KEY=VALUE']))",
          command, name, model.name()));
}

// The built-in model's default φ = (1, 0, 0.05) (ZubovOptions::q).
std::vector<double> gfl_default_phi() {
  const ZubovLyapunovOptions o;
  return {o.phi.begin(), o.phi.end()};
}

py::list pair(double a, double b) {
  py::list l;
  l.append(a);
  l.append(b);
  return l;
}

// The star-shaped part of {V < c} about the SEP (sublevel_boundary) as an (n, 2) array of
// absolute (δ rad, ω rad/s): `region` of zubov and of each ATRM expansion.
py::array_t<double> region_table(const Polynomial2& V, double c, double sep_delta, int rays) {
  CriticalLevelOptions lo;
  lo.rays = rays;
  std::vector<Eigen::Vector2d> boundary = sublevel_boundary(V, c, lo);
  for (Eigen::Vector2d& x : boundary) x[0] += sep_delta;
  return point_table(boundary);
}

py::dict stage_dict(const StageModel& s) {
  py::dict d;
  d["Zl_eff"] = pair(s.Zl_eff.real(), s.Zl_eff.imag());
  d["Zeq1"] = s.Zeq1;
  d["theta1"] = s.theta1;
  d["Zeq2"] = s.Zeq2;
  d["theta2"] = s.theta2;
  d["Pm"] = s.Pm;
  d["Pe"] = s.Pe;
  d["D"] = s.D;
  d["sep"] = s.has_equilibrium() ? py::object(pair(*s.sep_delta(), 0.0)) : py::none();
  d["uep"] = s.has_equilibrium() ? py::object(pair(*s.uep_delta(), 0.0)) : py::none();
  return d;
}

Result model_command(const OptionalParams& params) {
  const GflModel model(params.value_or(Params{}));
  const StageModel& normal = model.stage(Stage::kPreFault);
  py::dict d = stage_dict(normal);
  py::dict stages;
  stages["pre-fault"] = stage_dict(normal);
  stages["fault"] = stage_dict(model.stage(Stage::kFault));
  stages["post-fault"] = stage_dict(model.stage(Stage::kPostFault));
  d["stages"] = stages;
  d["scr"] = scr(model);
  d["scr_definition"] = kScrDefinition;
  const auto label = paper::scr_label(model.params());
  d["scr_paper_label"] = label ? py::object(py::float_(*label)) : py::none();
  d["inception_jump"] = model.fault_start()[1];
  d["params"] = py::cast(model.params()).attr("to_dict")();
  return Result("Model", d);
}

Result cct_command(const ModelFile* file, const std::optional<double>& rf,
                   const OptionalParams& params, bool no_jump, double tolerance, double t_max) {
  if (file) {
    refuse_gfl_options("cct", *file, {{"rf", rf.has_value()}, {"params", params.has_value()}});
    return cct_model_command(*file, no_jump, tolerance, t_max);
  }
  const Params p = with_rf(params, rf, "cct");
  CctOptions options;
  options.switching_jumps = !no_jump;
  options.tolerance = tolerance;
  options.t_max = t_max;
  options.validate();
  const GflModel model(p);
  CctResult r;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    r = real_cct(gfl_scenario(model), options);
    seconds = clock.seconds();
  }
  py::dict d;
  d["rf_ohm"] = p.Rf_ohm;
  d["cct"] = optional_number(r.cct);
  d["bracket"] =
      py::make_tuple(r.stable_tc, r.cct ? py::object(py::float_(r.unstable_tc)) : py::none());
  d["switching_jumps"] = options.switching_jumps;
  d["simulations"] = r.simulations;
  d["message"] = r.message;
  d["seconds"] = seconds;
  const int k = paper::fault_index(p.Rf_ohm);
  if (k >= 0 && paper::is_table_vi(p) && options.switching_jumps)
    d["paper_cct"] = paper::kRealCct[static_cast<size_t>(k)];
  return Result("Cct", d);
}

Result sd_command(const OptionalParams& params, const std::optional<double>& delta_left,
                  const std::optional<double>& delta_right, const std::optional<double>& omega_lo,
                  const std::optional<double>& omega_hi, const std::optional<double>& step,
                  const std::optional<double>& los_tolerance) {
  const GflModel model(params.value_or(Params{}));
  TrmOptions trm_options;
  if (delta_left) trm_options.delta_left = *delta_left;
  if (delta_right) trm_options.delta_right = *delta_right;
  if (omega_lo) trm_options.omega_lo = *omega_lo;
  if (omega_hi) trm_options.omega_hi = *omega_hi;
  OmegaCrOptions omega;
  if (step) omega.step = *step;
  if (los_tolerance) omega.los_tolerance = *los_tolerance;
  trm_options.validate("trm");
  omega.validate("omega_cr");
  omega.check_scan_lines("omega_cr", trm_options.omega_lo, trm_options.omega_hi);
  std::optional<StabilityDomain> domain;
  OmegaCrResult cr;
  double area = 0, trm_seconds = 0, seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    domain.emplace(trm(model, trm_options));
    trm_seconds = clock.seconds();
    area = domain->area();
    cr = omega_cr(*domain, omega);
    seconds = clock.seconds();
  }
  py::list boundary, curves;
  for (const ManifoldBranch& b : domain->boundary()) {
    boundary.append(point_table(b.points));
    py::dict c;
    c["uep"] = pair(domain->uep_delta() + 2 * kPi * b.uep_shift, 0.0);
    c["side"] = b.side;
    c["end"] = branch_end_name(b.end);
    c["points"] = b.points.size();
    curves.append(c);
  }
  std::vector<Eigen::Vector2d> los;
  for (const LineLos& l : cr.lines) los.emplace_back(l.omega, l.fraction);
  const Box& box = domain->box();
  py::dict box_dict;
  box_dict["delta"] = pair(box.delta_lo, box.delta_hi);
  box_dict["omega"] = pair(box.omega_lo, box.omega_hi);
  py::dict d;
  d["sep"] = pair(domain->sep_delta(), 0.0);
  d["box"] = box_dict;
  d["boundary"] = boundary;
  d["boundary_curves"] = curves;
  d["omega_cr"] = optional_number(cr.strict);
  d["omega_cr_bracket"] =
      py::make_tuple(optional_number(cr.strict_bracket[0]), optional_number(cr.strict_bracket[1]));
  d["omega_cr_practical"] = optional_number(cr.practical);
  d["omega_cr_practical_bracket"] = py::make_tuple(optional_number(cr.practical_bracket[0]),
                                                   optional_number(cr.practical_bracket[1]));
  d["los_tolerance"] = omega.los_tolerance;
  d["los_fraction"] = point_table(los);
  d["simulations"] = cr.simulations;
  // The library's thin_los_arcs, thin_los_width, thin_los_note and omega_cr_note (as the CLI's).
  d.attr("update")(py::module_::import("json").attr("loads")(thin_los_json(cr, omega)));
  d["area"] = area;
  d["trm_seconds"] = trm_seconds;
  d["seconds"] = seconds;
  return Result("Sd", d);
}

// The Zubov options as the CLI reads them; throws Error with the CLI's messages.
ZubovLyapunovOptions zubov_options(int degree, const std::vector<double>& phi,
                                   const std::string& form, const std::string& arithmetic, int rays,
                                   const char* where) {
  if (phi.size() != 3) throw Error(fmt::format("{}: --phi takes three numbers q0,q1,q2", where));
  if (form != "v" && form != "w")
    throw Error(fmt::format("{}: --form must be v or w, got '{}'", where, form));
  if (arithmetic != "exact" && arithmetic != "double")
    throw Error(fmt::format("{}: arithmetic must be exact or double, got '{}'", where, arithmetic));
  ZubovLyapunovOptions o;
  o.degree = degree;
  o.phi = {phi[0], phi[1], phi[2]};
  o.arithmetic = arithmetic == "double" ? Arithmetic::kDouble : Arithmetic::kExact;
  o.form = form == "w" ? ZubovForm::kW : ZubovForm::kV;
  o.rays = rays;
  return o;
}

Result zubov_command(const ModelFile* file, const std::optional<int>& degree_given,
                     const std::optional<std::vector<double>>& phi_given,
                     const std::optional<double>& rf, const OptionalParams& params,
                     const std::string& form, const std::string& arithmetic,
                     const std::optional<int>& rays_given, bool uncertified,
                     const std::optional<double>& t_max) {
  if (file) {
    refuse_gfl_options(
        "zubov", *file,
        {{"rf", rf.has_value()}, {"params", params.has_value()}, {"rays", rays_given.has_value()}});
    return zubov_model_command(*file, degree_given, phi_given, form, arithmetic, uncertified,
                               t_max);
  }
  const int degree = degree_given.value_or(ZubovLyapunovOptions{}.degree);
  const std::vector<double> phi = phi_given.value_or(gfl_default_phi());
  const int rays = rays_given.value_or(ZubovLyapunovOptions{}.rays);
  const Params p = with_rf(params, rf, "zubov");
  const ZubovLyapunovOptions o = zubov_options(degree, phi, form, arithmetic, rays, "zubov");
  const GflModel model(p);
  o.validate("zubov");
  const EcctOptions ecct = ecct_options(t_max, "zubov");
  std::optional<ZubovLyapunov> build;
  std::optional<ZubovAssessment> a;
  ExactArea exact;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    exact = exact_domain_area(model);
    build.emplace(build_zubov_lyapunov(model, o, "zubov"));
    ZubovAssessmentOptions ao;
    ao.prove = !uncertified;
    ao.ecct = ecct;
    ao.area.rays = rays;
    a.emplace(assess_zubov(model, *build, exact, ao));
    seconds = clock.seconds();
  }
  // The library's fields (solvers/zubov_assessment.h: certified level and figures, `sampled`).
  py::dict d = py::module_::import("json").attr("loads")(to_json(*a, build->level));
  const std::optional<double>& c = a->certified.c;
  d["degree"] = degree;
  d["phi"] = py::make_tuple(o.phi[0], o.phi[1], o.phi[2]);
  d["form"] = form;
  d["arithmetic"] = arithmetic;
  d["zubov_status"] = build->zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned";
  if (form == "w" && c) d["c_v"] = 1.0 - std::exp(-*c);
  d["coefficients"] = coefficient_table(build->zu.V);
  d["V"] = py::cast(build->zu.V);
  d["sep_delta"] = model.sep_delta();
  d["region"] = c ? py::object(region_table(build->zu.V, *c, model.sep_delta(), rays)) : py::none();
  d["rf_ohm"] = p.Rf_ohm;
  d["trm_area"] = optional_number(exact.area);
  d["seconds"] = seconds;
  return Result("Zubov", d);
}

Result ablm_command(const std::string& approx, const std::optional<double>& rf,
                    const OptionalParams& params, const std::optional<double>& t_max) {
  Stopwatch clock;
  const Params p = with_rf(params, rf, "ablm");
  const EcctOptions eo = ecct_options(t_max, "ablm");
  AblmApproximation approximation;
  if (approx == "ray")
    approximation = AblmApproximation::kRay;
  else if (approx == "trapezoid")
    approximation = AblmApproximation::kTrapezoid;
  else if (approx == "none")
    approximation = AblmApproximation::kNone;
  else
    throw Error(fmt::format("ablm: --approx must be ray, trapezoid or none, got '{}'", approx));
  const GflModel model(p);
  const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(), approximation);
  const double c = V.critical_level();
  EcctResult e;
  std::vector<LyapunovViolation> violations;
  {
    py::gil_scoped_release release;
    const ScalarField value = [&V](const Vec2& x) { return V.value(x); };
    e = ecct(gfl_scenario(model), EcctRegion::level_crossing(value, c), eo);
    violations = lyapunov_violations(value, c, post_fault_field(model));
  }
  const std::optional<LyapunovViolation> violation = worst_violation(violations);
  py::dict d;
  d["approx"] = ablm_approximation_name(approximation);
  d["rf_ohm"] = p.Rf_ohm;
  d["c"] = c;
  d["closest_uep"] = V.closest_uep();
  d["ecct"] = optional_number(e.ecct);
  d["cct"] = optional_number(e.cct);
  d["error"] = optional_number(e.error);
  d["ecct_message"] = e.message;
  d["conservative"] = false;  // SPEC §4: ABLM estimates are radical
  d["estimate_below_real"] = e.ecct && e.cct && *e.ecct <= *e.cct;
  if (violation) {
    py::dict v;
    v["x"] = pair(violation->x[0], violation->x[1]);
    v["vdot"] = violation->vdot;
    v["value"] = violation->value;
    d["lyapunov_violation"] = v;
  } else {
    d["lyapunov_violation"] = py::none();
  }
  // Every sample of the origin's part of {V < c} where V̇ > 0: rows (x1 rad, x2 rad/s, V̇).
  py::array_t<double> table({static_cast<py::ssize_t>(violations.size()), py::ssize_t{3}});
  auto rows = table.mutable_unchecked<2>();
  for (size_t k = 0; k < violations.size(); ++k) {
    rows(k, 0) = violations[k].x[0];
    rows(k, 1) = violations[k].x[1];
    rows(k, 2) = violations[k].vdot;
  }
  d["violations"] = table;
  d["V"] = py::cast(V);
  d["sep_delta"] = model.sep_delta();
  d["seconds"] = clock.seconds();
  return Result("Ablm", d);
}

// `codegen --method zubov`: the evaluator header (SPEC §7) as text, also written to `out`
// when given; the same banner inputs as the CLI's.
std::string codegen_command(const ModelFile* file, const std::optional<int>& degree_given,
                            const std::optional<std::vector<double>>& phi_given,
                            const std::optional<double>& rf, const OptionalParams& params,
                            const std::string& lang, const std::string& precision,
                            const std::string& name, const std::optional<std::string>& scheme_given,
                            const std::optional<bool>& wrap_given, const std::string& arithmetic,
                            const std::optional<int>& rays_given,
                            const std::optional<std::string>& out, bool uncertified) {
  if (file) {
    refuse_gfl_options("codegen", *file,
                       {{"rf", rf.has_value()},
                        {"params", params.has_value()},
                        {"scheme", scheme_given.has_value()},
                        {"wrap", wrap_given.has_value()},
                        {"rays", rays_given.has_value()}});
    return codegen_model_command(*file, degree_given, phi_given, lang, precision, name, arithmetic,
                                 out, uncertified);
  }
  const int degree = degree_given.value_or(ZubovLyapunovOptions{}.degree);
  const std::vector<double> phi = phi_given.value_or(gfl_default_phi());
  const std::string scheme = scheme_given.value_or("horner2");
  const bool wrap = wrap_given.value_or(true);
  const int rays = rays_given.value_or(ZubovLyapunovOptions{}.rays);
  const Params p = with_rf(params, rf, "codegen");
  const CodegenOptions options = codegen_options(lang, precision, scheme);
  validate_evaluator_name(name);
  const ZubovLyapunovOptions o = zubov_options(degree, phi, "v", arithmetic, rays, "codegen");
  const GflModel model(p);
  std::optional<ZubovLyapunov> build;
  {
    py::gil_scoped_release release;
    build.emplace(build_zubov_lyapunov(model, o, "codegen"));
  }
  EvaluatorSpec spec = zubov_evaluator_spec(model, *build, o);
  spec.name = name;
  spec.wrap = wrap;
  if (!uncertified) {
    py::gil_scoped_release release;
    certify_evaluator(model, spec);
  }
  if (out) write_evaluator(*out, spec, options);
  return generate_evaluator(spec, options);
}

// "sampled", "sampled, no growth" (t_used = 0: V is the previous expansion's) or "level check
// failed", as `lyapkit atrm` labels an expansion.
const char* expansion_status(const AtrmResult& r, const AtrmExpansion& x) {
  if (!x.sampled) return "level check failed";
  return &x != &r.expansions.front() && x.t_used == 0 ? "sampled, no growth" : "sampled";
}

// `lyapkit certify`: the candidate (Zubov or ATRM, as the CLI builds it) and its certificate;
// the fields are the CLI's --json object (solvers/certify.h to_json, parsed by Python's json).
// With model= (`certify --model FILE`): Zubov's V^(M) of the model file (certify_model_command).
Result certify_command(const ModelFile* file, const std::string& method,
                       const std::optional<int>& degree,
                       const std::optional<std::vector<double>>& phi_given,
                       const std::optional<std::vector<double>>& v0,
                       const std::optional<double>& k0,
                       const std::optional<std::vector<int>>& degrees,
                       const std::optional<double>& level, const std::optional<double>& rf,
                       const OptionalParams& params, bool search,
                       const std::optional<double>& t_max) {
  if (file) {
    refuse_gfl_options("certify", *file,
                       {{"rf", rf.has_value()},
                        {"params", params.has_value()},
                        {"v0", v0.has_value()},
                        {"k0", k0.has_value()},
                        {"degrees", degrees.has_value()}});
    return certify_model_command(*file, method, degree.value_or(default_certify_degree(*file)),
                                 phi_given, level, search, t_max);
  }
  const std::vector<double> phi = phi_given.value_or(gfl_default_phi());
  const Params p = with_rf(params, rf, "certify");
  CertifyOptions o;
  o.level = level;
  o.search = search;
  o.ecct = ecct_options(t_max, "certify");
  if (phi.size() != 3) throw Error("certify: --phi takes three numbers q0,q1,q2");
  ZubovLyapunovOptions zo;
  zo.degree = degree.value_or(zo.degree);
  zo.phi = {phi[0], phi[1], phi[2]};
  AtrmOptions ao;
  if (v0 && v0->size() != 3) throw Error("certify: --v0 takes three numbers a,b,c");
  if (v0) ao.v0 = std::array<double, 3>{(*v0)[0], (*v0)[1], (*v0)[2]};
  ao.k0 = k0;
  if (degrees) ao.degrees = *degrees;
  std::optional<CertifiedCandidate> c;
  run_interruptible([&](const std::function<bool()>& should_stop) {
    o.should_stop = should_stop;
    c.emplace(certify_method(GflModel(p), method, zo, ao, o));
  });
  py::dict fields = py::module_::import("json").attr("loads")(to_json(c->result));
  fields["method"] = c->method;
  fields["candidate"] = c->note;
  fields["rf_ohm"] = p.Rf_ohm;
  fields["V"] = py::cast(c->V);
  return {"certify", fields};
}

Result atrm_command(const std::optional<std::vector<double>>& v0, const std::optional<double>& k0,
                    const std::optional<std::vector<int>>& degrees, const std::optional<double>& rf,
                    const OptionalParams& params, const std::optional<double>& margin,
                    const std::optional<double>& t_max) {
  Stopwatch clock;
  const Params p = with_rf(params, rf, "atrm");
  AtrmOptions o;
  if (v0 && v0->size() != 3) throw Error("atrm: --v0 takes three numbers a,b,c");
  if (v0) o.v0 = std::array<double, 3>{(*v0)[0], (*v0)[1], (*v0)[2]};
  o.k0 = k0;
  o.margin = margin;
  if (degrees) o.degrees = *degrees;
  o.ecct = ecct_options(t_max, "atrm");
  o.validate("atrm");
  const GflModel model(p);
  std::optional<AtrmResult> result;
  {
    py::gil_scoped_release release;
    result.emplace(atrm(model, o));
  }
  const AtrmResult& r = *result;
  const AtrmExpansion& shown = r.reported();
  py::list ts, rows;
  for (const AtrmExpansion& x : r.expansions) {
    ts.append(x.t_s);
    py::dict row;
    row["degree"] = x.degree;
    row["t_s"] = x.t_s;
    row["t_used"] = x.t_used;
    row["t_s_found"] = x.t_s_found;
    row["fell_back"] = x.fell_back;
    row["level"] = x.level;
    row["check_c"] = optional_number(x.check.c);
    row["check_sampled"] = x.check.verified;
    row["sampled"] = x.sampled;
    row["status"] = expansion_status(r, x);
    row["reason"] = x.reason.empty() ? py::object(py::none()) : py::object(py::str(x.reason));
    row["t_s_reason"] = x.t_s_reason;
    row["closed_form_residual"] = x.closed_form_residual;
    row["area"] = optional_number(x.area);
    row["ecct"] = optional_number(x.ecct);
    row["error"] = optional_number(x.error);
    row["V"] = py::cast(x.V);
    row["region"] = region_table(x.V, x.level, model.sep_delta(), CriticalLevelOptions{}.rays);
    row["seconds"] = x.seconds;
    rows.append(row);
  }
  py::dict d;
  d["rf_ohm"] = p.Rf_ohm;
  d["v0"] = py::make_tuple(r.V0.at(2, 0), r.V0.at(1, 1), r.V0.at(0, 2));
  d["k0"] = r.k0;
  d["start_level"] = optional_number(r.start_level);
  d["sound_start"] = r.sound_start;
  d["degrees"] = o.degrees;
  d["t_s"] = ts;
  d["degree"] = shown.degree;
  d["reported"] = r.best ? "best sampled expansion" : "last expansion (none sampled)";
  d["level"] = shown.level;
  d["area"] = optional_number(shown.area);
  d["ecct"] = optional_number(shown.ecct);
  d["cct"] = optional_number(r.cct);
  d["error"] = optional_number(shown.error);
  d["ecct_message"] = r.ecct_message;
  d["sampled"] = r.sampled;
  d["certified"] = r.certified;
  d["decision"] = decision_name(r.certificate->decision);
  d["conservative"] = r.conservative;
  d["expansions"] = rows;
  d["message"] = r.message;
  d["coefficients"] = coefficient_table(shown.V);
  d["certify"] = py::module_::import("json").attr("loads")(to_json(*r.certificate));
  d["V"] = py::cast(shown.V);
  d["sep_delta"] = model.sep_delta();
  d["seconds"] = clock.seconds();
  return Result("Atrm", d);
}

bool on_off(const std::string& text, const char* option) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw Error(fmt::format("simulate: {} must be on or off, got '{}'", option, text));
}

// The trace as named columns (SPEC §7 trace_csv's): t s, U_c p.u., delta rad, omega rad/s,
// f_hz Hz, reset/lvrt/fault flags, i_d/i_q p.u.
py::dict trace_columns(const std::vector<TraceRow>& trace) {
  const auto n = static_cast<py::ssize_t>(trace.size());
  py::array_t<double> t(n), uc(n), delta(n), omega(n), f(n), id(n), iq(n);
  py::array_t<bool> reset(n), lvrt(n), fault(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const TraceRow& row = trace[static_cast<size_t>(k)];
    t.mutable_at(k) = row.t;
    uc.mutable_at(k) = row.uc;
    delta.mutable_at(k) = row.delta;
    omega.mutable_at(k) = row.omega;
    f.mutable_at(k) = row.f_hz;
    reset.mutable_at(k) = row.reset;
    lvrt.mutable_at(k) = row.lvrt;
    fault.mutable_at(k) = row.fault;
    id.mutable_at(k) = row.i_d;
    iq.mutable_at(k) = row.i_q;
  }
  py::dict d;
  d["t"] = t;
  d["U_c"] = uc;
  d["delta"] = delta;
  d["omega"] = omega;
  d["f_hz"] = f;
  d["reset"] = reset;
  d["lvrt"] = lvrt;
  d["fault"] = fault;
  d["i_d"] = id;
  d["i_q"] = iq;
  return d;
}

Result simulate_command(double fault_duration, const std::string& reset, const std::string& lvrt,
                        const std::optional<std::string>& limiter,
                        const std::optional<double>& fault_start,
                        const std::optional<double>& t_end,
                        const std::optional<double>& omega_reset, int degree,
                        const std::vector<double>& phi, int rays, const OptionalParams& params,
                        const std::optional<std::string>& trace) {
  Stopwatch clock;
  const Params p = params.value_or(Params{});
  SimulationOptions options;
  options.fault_duration = fault_duration;
  if (fault_start) options.fault_start = *fault_start;
  if (t_end) options.t_end = *t_end;
  if (omega_reset) options.reset.omega_cr = *omega_reset;
  options.lvrt.enabled = on_off(lvrt, "--lvrt");
  options.limiter.enabled = limiter ? on_off(*limiter, "--limiter") : options.lvrt.enabled;
  options.reset.mode = parse_reset_mode(reset);
  options.validate("simulate");
  if (phi.size() != 3) throw Error("simulate: --phi takes three numbers q0,q1,q2");
  if (rays < 8) throw Error(fmt::format("simulate: --rays must be >= 8, got {}", rays));
  ZubovLyapunovOptions zb;
  zb.degree = degree;
  zb.phi = {phi[0], phi[1], phi[2]};
  zb.rays = rays;
  const GflModel model(p);
  std::optional<ResetTrigger> trigger;
  SimulationResult r;
  {
    py::gil_scoped_release release;
    trigger.emplace(make_reset_trigger(model, build_zubov_lyapunov(model, zb, "simulate")));
    r = simulate(model, *trigger, options);
  }
  if (trace) write_file_atomically(*trace, trace_csv(r.trace), "simulate --trace");
  const double sep = model.sep_delta();
  py::dict d;
  d["synchronized"] = r.synchronized;
  d["outcome"] = r.outcome;
  d["slips"] = r.slips;
  d["slips_from"] = r.slips_from_reset ? "reset" : "clearing";
  d["settled_sep_k"] = r.settled_sep_k ? py::object(py::int_(*r.settled_sep_k)) : py::none();
  d["state_at_exit"] =
      r.decided ? py::object(pair(r.state_at_exit[0], r.state_at_exit[1])) : py::none();
  d["state_at_exit_shifted"] =
      r.decided ? py::object(pair(r.state_at_exit[0] - sep, r.state_at_exit[1])) : py::none();
  d["t_exit"] = r.t_exit;
  d["v_at_exit"] = r.decided ? py::object(py::float_(r.v_at_exit)) : py::none();
  d["decided"] = r.decided;
  d["level"] = optional_number(r.level);
  d["decision"] = "certified";
  d["certified"] = trigger->certified();
  d["certificate"] = trigger->certificate_message;
  d["level_sampled"] = trigger->spec.level;
  d["level_sampled_check"] = trigger->level_verified;
  d["reset"] = reset_mode_name(options.reset.mode);
  d["judged_unstable"] = r.judged_unstable;
  d["reset_fired"] = r.reset_fired;
  d["reset_time"] = optional_number(r.reset_time);
  d["state_after_reset"] =
      r.reset_fired ? py::object(pair(r.state_after_reset[0], r.state_after_reset[1])) : py::none();
  d["limiter_reached"] = r.limiter_reached;
  d["final_state"] = pair(r.final_state[0], r.final_state[1]);
  d["final_offset"] = r.final_offset;
  d["lvrt_at_end"] = r.lvrt_at_end;
  d["pre_fault_uc"] = r.pre_fault_uc;
  d["sep_delta"] = sep;
  d["trace_csv"] = trace ? py::object(py::str(*trace)) : py::none();
  d["lvrt"] = options.lvrt.enabled ? "on" : "off";
  d["limiter"] = options.limiter.enabled ? "on" : "off";
  d["fault_start"] = options.fault_start;
  d["fault_duration"] = options.fault_duration;
  d["t_end"] = options.t_end;
  d["f_max_hz"] = options.limiter.f_max_hz;
  d["f_min_hz"] = options.limiter.f_min_hz;
  d["omega_reset"] = options.reset.omega_cr;
  d["zubov_degree"] = zb.degree;
  d["phi"] = phi;
  if (options.lvrt.enabled) {
    py::dict rule;
    rule["u_threshold"] = options.lvrt.u_threshold;
    rule["k_q"] = options.lvrt.k_q;
    rule["i_max"] = options.lvrt.i_max;
    rule["id_ramp"] = options.lvrt.id_ramp;
    rule["t_measure"] = options.lvrt.t_measure;
    d["lvrt_rule"] = rule;
  }
  d["trace"] = trace_columns(r.trace);
  d["seconds"] = clock.seconds();
  return Result("Simulate", d);
}

}  // namespace

CodegenOptions codegen_options(const std::string& lang, const std::string& precision,
                               const std::string& scheme) {
  CodegenOptions options;
  if (lang == "c")
    options.language = CodegenLanguage::kC;
  else if (lang == "cpp")
    options.language = CodegenLanguage::kCpp;
  else
    throw Error(fmt::format("codegen: --lang must be c or cpp, got '{}'", lang));
  if (precision == "double")
    options.precision = CodegenPrecision::kDouble;
  else if (precision == "float")
    options.precision = CodegenPrecision::kFloat;
  else
    throw Error(fmt::format("codegen: --precision must be double or float, got '{}'", precision));
  if (scheme == "horner")
    options.scheme = EvaluationScheme::kHorner;
  else if (scheme == "horner2")
    options.scheme = EvaluationScheme::kSecondOrderHorner;
  else
    throw Error(fmt::format("codegen: --scheme must be horner or horner2, got '{}'", scheme));
  return options;
}

void bind_commands(py::module_& m) {
  using py::arg;
  const py::none none;
  py::class_<AblmFunction>(m, "AblmFunction",
                           "An ABLM V(x1, x2) (eq. (5) with (7) or (8)) in shifted coordinates "
                           "x1 = delta - delta_s (rad), x2 = omega (rad/s).")
      .def(
          "__call__",
          [](AblmFunction& V, const py::object& x1, const py::object& x2) {
            // Non-const: pybind11 2.10's vectorize cannot pass a const reference through.
            static auto value = py::vectorize([](AblmFunction& V, double x1, double x2) {
              return V.value(Eigen::Vector2d(x1, x2));
            });
            const auto [a, b] = point_arrays(x1, x2, "AblmFunction");
            return value(V, a, b);
          },
          arg("x1"), arg("x2"), "V at (x1, x2); broadcasts over NumPy arrays (C++)")
      .def_property_readonly("critical_level", &AblmFunction::critical_level);
  m.def("model", &model_command, arg("params") = none,
        "Stages, equilibria and SCR of the GFL model (`lyapkit model`).");
  m.def("cct", &cct_command, py::kw_only(), arg("model") = none, arg("rf") = none,
        arg("params") = none, arg("no_jump").noconvert() = false,
        arg("tolerance") = CctOptions{}.tolerance, arg("t_max") = CctOptions{}.t_max,
        "Real CCT by simulation, s (`lyapkit cct --rf OHM`); rf in ohm, default params.Rf_ohm. "
        "With model=ModelFile: that model's fault scenario (`lyapkit cct --model FILE`).");
  m.def("sd", &sd_command, py::kw_only(), arg("params") = none, arg("delta_left") = none,
        arg("delta_right") = none, arg("omega_lo") = none, arg("omega_hi") = none,
        arg("step") = none, arg("los_tolerance") = none,
        "Exact stability domain by TRM, omega_cr and area (`lyapkit sd`); boundary is a list "
        "of (n, 2) arrays of (delta rad, omega rad/s).");
  const ZubovLyapunovOptions zo;
  m.def("zubov", &zubov_command, py::kw_only(), arg("model") = none, arg("degree") = none,
        arg("phi") = none, arg("rf") = none, arg("params") = none, arg("form") = "v",
        arg("arithmetic") = "exact", arg("rays") = none, arg("uncertified").noconvert() = false,
        arg("t_max") = none,
        "Zubov V^(M), its certified level c (interval proof) with the region's area, coverage "
        "and eCCT (`lyapkit zubov`; t_max: the longest fault duration searched, s, default 2), "
        "the sampled level's figures in `sampled` (not proved; "
        "uncertified=True skips the proof); region: the certified level's star-shaped boundary "
        "(absolute delta rad, omega rad/s). V is a Polynomial "
        "in shifted coordinates. phi: q0, q1, q2 (default 1, 0, 0.05); rays default 720. With "
        "model=ModelFile (`lyapkit zubov --model FILE`): the n(n+1)/2 phi coefficients "
        "(default x1^2 + 0.05 (x2^2 + ...)), coverage of the simulated reference sample "
        "(reference_points, reference_settled); V is a PolynomialN of y = x - sep.");
  m.def("ablm", &ablm_command, py::kw_only(), arg("approx") = "ray", arg("rf") = none,
        arg("params") = none, arg("t_max") = none,
        "ABLM V, level and eCCT (`lyapkit ablm`; t_max as zubov's); never conservative. V is "
        "callable; violations "
        "holds every sampled point of {V < c} with dV/dt > 0 as rows (x1, x2, dV/dt).");
  m.def("codegen", &codegen_command, py::kw_only(), arg("model") = none, arg("degree") = none,
        arg("phi") = none, arg("rf") = none, arg("params") = none, arg("lang") = "c",
        arg("precision") = "double", arg("name") = "lyapkit_v", arg("scheme") = none,
        arg("wrap").noconvert() = none, arg("arithmetic") = "exact", arg("rays") = none,
        arg("out") = none, arg("uncertified").noconvert() = false,
        "Evaluator header of Zubov's V (`lyapkit codegen --method zubov`) as text, its "
        "is_inside the certified region (uncertified=True: only the sampled is_inside_sampled, "
        "not proved); written to "
        "`out` too when given. scheme horner2 (or horner), wrap True, rays 720 by default. With "
        "model=ModelFile (`codegen --model FILE`): the header for that model's states.");
  m.def("atrm", &atrm_command, py::kw_only(), arg("v0") = none, arg("k0") = none,
        arg("degrees") = none, arg("rf") = none, arg("params") = none, arg("margin") = none,
        arg("t_max") = none,
        "ATRM expansions, t_s and eCCT (`lyapkit atrm`; t_max as zubov's); sound default start "
        "without v0. "
        "sampled: an expansion passes the level check on rays (not proved); certified: the "
        "interval proof of the reported region {V <= k0}, decision 'certified', 'refuted' or "
        "'not decided', certify: its certificate.");
  m.def("certify", &certify_command, py::kw_only(), arg("model") = none, arg("method") = "zubov",
        arg("degree") = none, arg("phi") = none, arg("v0") = none, arg("k0") = none,
        arg("degrees") = none, arg("level") = none, arg("rf") = none, arg("params") = none,
        arg("search").noconvert() = true, arg("t_max") = none,
        "Interval (Arb) proof of {x in B : V <= c} and the largest certified level "
        "(`lyapkit certify`; search=False is --no-search; t_max as zubov's, for the eCCT): "
        "decision 'certified', 'refuted' (with "
        "counterexample, at c_refuted) or 'not decided' (c_not_decided, not_decided: where and "
        "why). degree default 16; phi: q0, q1, q2 "
        "(default 1, 0, 0.05). "
        "With model=ModelFile (`certify --model FILE`, n <= 3 states, method zubov): Zubov's "
        "V^(M) of the model (degree default 16 for 2 states, 6 for 3) with its n(n+1)/2 phi "
        "coefficients, proved with the model's own dynamics; V is a PolynomialN of y = x - sep.");
  const SimulationOptions so;
  m.def("simulate", &simulate_command, py::kw_only(), arg("fault_duration"), arg("reset") = "none",
        arg("lvrt") = "on", arg("limiter") = none, arg("fault_start") = so.fault_start,
        arg("t_end") = so.t_end, arg("omega_reset") = so.reset.omega_cr, arg("degree") = zo.degree,
        arg("phi") = gfl_default_phi(), arg("rays") = zo.rays, arg("params") = none,
        arg("trace") = none,
        "Time-domain run with LVRT and Zubov-triggered PLL reset (`lyapkit simulate`); "
        "trace holds NumPy columns t, U_c, delta, omega, f_hz, reset, lvrt, fault, i_d, i_q.");
}

}  // namespace lyapkit::python
