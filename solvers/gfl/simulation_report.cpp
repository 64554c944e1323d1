#include "solvers/gfl/simulation_report.h"

#include <fmt/format.h>

#include <iterator>
#include <nlohmann/json.hpp>

#include "solvers/report_json_internal.h"

namespace lyapkit {

namespace {

std::string number_text(const std::optional<double>& v) {
  return v ? fmt::format("{:.6f}", *v) : std::string("none");
}

nlohmann::json pair(const Vec2& x) { return {x[0], x[1]}; }

// "certified" or "sampled, not proved": the kind of region a decision was made with.
const char* region_word(const ResetTrigger& trigger) {
  return trigger.region == TriggerRegion::kSampled ? "sampled, not proved" : "certified";
}

// The trigger's keys of both reports.
nlohmann::json trigger_json(const ResetTrigger& trigger, const ZubovLyapunovOptions& zubov) {
  return {{"decision", trigger.region == TriggerRegion::kSampled ? "sampled" : "certified"},
          {"certified", trigger.certified()},
          {"certificate", trigger.certificate_message},
          {"level_sampled", trigger.spec.level},
          {"level_sampled_check", trigger.level_verified},
          {"zubov_degree", zubov.degree},
          {"phi", trigger.phi}};
}

nlohmann::json options_json(const SimulationOptions& o) {
  nlohmann::json j = {{"reset", reset_mode_name(o.reset.mode)},
                      {"lvrt", o.lvrt.enabled ? "on" : "off"},
                      {"limiter", o.limiter.enabled ? "on" : "off"},
                      {"fault_start", o.fault_start},
                      {"fault_duration", o.fault_duration},
                      {"t_end", o.t_end},
                      {"f_max_hz", o.limiter.f_max_hz},
                      {"f_min_hz", o.limiter.f_min_hz},
                      {"omega_reset", o.reset.omega_cr}};
  if (o.lvrt.enabled)
    j["lvrt_rule"] = {{"u_threshold", o.lvrt.u_threshold},
                      {"k_q", o.lvrt.k_q},
                      {"i_max", o.lvrt.i_max},
                      {"id_ramp", o.lvrt.id_ramp},
                      {"t_measure", o.lvrt.t_measure}};
  return j;
}

nlohmann::json result_json(const SimulationResult& r, double sep) {
  const nlohmann::json none;
  return {{"synchronized", r.synchronized},
          {"outcome", r.outcome},
          {"slips", r.slips},
          {"slips_from", r.slips_from_reset ? "reset" : "clearing"},
          {"settled_sep_k", r.settled_sep_k ? nlohmann::json(*r.settled_sep_k) : none},
          {"state_at_exit", r.decided ? pair(r.state_at_exit) : none},
          {"state_at_exit_shifted",
           r.decided ? nlohmann::json{r.state_at_exit[0] - sep, r.state_at_exit[1]} : none},
          {"t_exit", r.t_exit},
          {"v_at_exit", r.decided ? nlohmann::json(r.v_at_exit) : none},
          {"decided", r.decided},
          {"level", internal::optional_json(r.level)},
          {"judged_unstable", r.judged_unstable},
          {"reset_fired", r.reset_fired},
          {"reset_time", internal::optional_json(r.reset_time)},
          {"state_after_reset", r.reset_fired ? pair(r.state_after_reset) : none},
          {"limiter_reached", r.limiter_reached},
          {"final_state", pair(r.final_state)},
          {"final_offset", r.final_offset},
          {"lvrt_at_end", r.lvrt_at_end},
          {"pre_fault_uc", r.pre_fault_uc}};
}

// The rules of the run: reset, LVRT, limiter, fault; a note when LVRT is on in steady state.
void rules_text(std::string& out, const SimulationOptions& o, const SimulationResult& r) {
  auto to = std::back_inserter(out);
  fmt::format_to(
      to,
      "PLL-reset simulation (SPEC §5): reset {}, LVRT {}, limiter {}, fault at {:g} s for {:g} "
      "s\n",
      reset_mode_name(o.reset.mode), o.lvrt.enabled ? "on" : "off",
      o.limiter.enabled ? "on" : "off", o.fault_start, o.fault_duration);
  if (o.lvrt.enabled)
    fmt::format_to(to,
                   "LVRT rule     I_q = {:g}*({:g} - U) below {:g} p.u., I_max = {:g} p.u., "
                   "I_d ramp {:g} p.u./s\n",
                   o.lvrt.k_q, o.lvrt.u_threshold, o.lvrt.u_threshold, o.lvrt.i_max,
                   o.lvrt.id_ramp);
  if (o.limiter.enabled)
    fmt::format_to(to, "limiter       {:g} .. {:g} Hz\n", o.limiter.f_min_hz, o.limiter.f_max_hz);
  else
    fmt::format_to(to, "limiter       off (SPEC §1: the PLL frequency is not bounded)\n");
  if (o.lvrt.enabled && r.pre_fault_uc < o.lvrt.u_threshold)
    fmt::format_to(to,
                   "note          pre-fault |U_c| = {:.4f} p.u. is below the LVRT threshold: "
                   "LVRT is active in steady state\n",
                   r.pre_fault_uc);
}

// The decision at the LVRT exit and the reset.
void decision_text(std::string& out, const SimulationReport& s) {
  const SimulationResult& r = s.result;
  const SimulationOptions& o = s.options;
  auto to = std::back_inserter(out);
  if (!r.decided) {
    fmt::format_to(to, "decision      none: LVRT never exited after clearing\n");
    return;
  }
  const std::string inside = fmt::format("inside the {} region", region_word(s.trigger));
  fmt::format_to(to, "decision at   t = {:.4f} s ({:.4f} s after clearing)\n", r.t_exit,
                 r.t_exit - o.fault_start - o.fault_duration);
  fmt::format_to(to, "state         delta = {:.4f} rad (shifted {:.4f}), omega = {:.4f} rad/s\n",
                 r.state_at_exit[0], r.state_at_exit[0] - s.sep_delta, r.state_at_exit[1]);
  fmt::format_to(to, "V             {:.6g}  ({} level c = {}, Zubov M = {}) -> {}\n", r.v_at_exit,
                 region_word(s.trigger), number_text(r.level), s.zubov.degree,
                 r.judged_unstable ? "outside: judged unstable" : inside);
  fmt::format_to(to, "region        {}\n", s.trigger.certificate_message);
  if (r.reset_fired)
    fmt::format_to(to, "reset         fired at t = {:.4f} s -> delta = {:.4f}, omega = {:.4f}\n",
                   *r.reset_time, r.state_after_reset[0], r.state_after_reset[1]);
  else
    fmt::format_to(to, "reset         not fired ({})\n",
                   r.judged_unstable ? "judged unstable, reset none" : inside);
}

}  // namespace

std::string SimulationReport::to_json() const {
  nlohmann::json j = result_json(result, sep_delta);
  j.update(trigger_json(trigger, zubov));
  j.update(options_json(options));
  j["sep_delta"] = sep_delta;
  j["trace_csv"] = trace_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(trace_path);
  j["seconds"] = seconds;
  return internal::json_text(j);
}

std::string SimulationReport::report() const {
  std::string out;
  rules_text(out, options, result);
  decision_text(out, *this);
  const SimulationResult& r = result;
  auto to = std::back_inserter(out);
  fmt::format_to(to, "outcome       {}\n", r.outcome);
  fmt::format_to(to, "synchronised  {}\n", r.synchronized ? "yes" : "no");
  fmt::format_to(to, "settled on    {}\n",
                 r.settled_sep_k
                     ? fmt::format("delta_s {:+d}*2pi (k = {})", *r.settled_sep_k, *r.settled_sep_k)
                     : std::string("no SEP"));
  fmt::format_to(to, "slips         {} after {}\n", r.slips,
                 r.slips_from_reset ? "the reset" : "clearing");
  if (!trace_path.empty()) fmt::format_to(to, "trace         {}\n", trace_path);
  fmt::format_to(to, "seconds       {:.2f}\n", seconds);
  return out;
}

std::string PostFaultRunReport::to_json() const {
  nlohmann::json path = nlohmann::json::array();
  for (const Eigen::VectorXd& x : fate.path) path.push_back({x[0], x[1]});
  nlohmann::json j = trigger_json(trigger, zubov);
  j.update({{"from", {from[0], from[1]}},
            {"v", v},
            {"level", internal::optional_json(trigger.level())},
            {"inside", inside},
            {"inside_sampled", inside_sampled},
            {"settled", fate.settled},
            {"settled_sep_k", fate.settled ? nlohmann::json(fate.sep_index) : nullptr},
            {"synchronized", fate.settled && fate.sep_index == 0},
            {"outcome", fate.reason},
            {"t_decided", fate.t},
            {"trajectory", path},
            {"sep_delta", sep_delta},
            {"seconds", seconds}});
  return internal::json_text(j);
}

std::string PostFaultRunReport::report() const {
  std::string out;
  auto to = std::back_inserter(out);
  fmt::format_to(to, "post-fault run from delta = {:g} rad, omega = {:g} rad/s (SPEC §1)\n",
                 from[0], from[1]);
  fmt::format_to(to, "V             {:.6g}  ({} level c = {}, Zubov M = {}) -> {}\n", v,
                 region_word(trigger), number_text(trigger.level()), zubov.degree,
                 inside ? fmt::format("inside the {} region", region_word(trigger))
                        : "outside: a reset would fire");
  fmt::format_to(to, "region        {}\n", trigger.certificate_message);
  fmt::format_to(to, "sampled       V <= {:.6f} on the segment from the SEP: {} (not proved)\n",
                 trigger.spec.level, inside_sampled ? "yes" : "no");
  fmt::format_to(to, "outcome       {} (at t = {:.3f} s)\n", fate.reason, fate.t);
  fmt::format_to(to, "seconds       {:.2f}\n", seconds);
  return out;
}

PostFaultRunReport post_fault_run(const FaultScenario& scenario, const ZubovLyapunovOptions& zubov,
                                  const ResetTrigger& trigger, const Vec2& from) {
  PostFaultRunReport r{from, zubov, trigger};
  ClassifyOptions co;
  co.record_path = true;
  r.fate = classify(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium(), from, co);
  r.v = trigger.value(from[0], from[1]);
  r.inside = trigger.inside(from[0], from[1]);
  r.inside_sampled = trigger.inside_sampled(from[0], from[1]);
  r.sep_delta = scenario.post_fault_equilibrium()[0];
  return r;
}

}  // namespace lyapkit
