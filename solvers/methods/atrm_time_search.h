// The shared steps of ATRM (paper §IV.D) in any dimension: the t_s search of one expansion, the
// degree list and the sound start's level.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lyapkit {

// The t_s search of one expansion (paper §IV.D), shared by atrm and atrm_n
// (solvers/methods/atrm_n.h): steps t_first·growth^k while V_t passes its level check, then
// bisection of the first failure to t_tol. All in s of reversed time.
struct AtrmTimeSearch {
  double t_first = 0.02, growth = 1.6, t_max = 5.0, t_tol = 2e-4;
  // Throws Error("WHERE: FIELD must be ...") unless t_max is in (0, 100] s, t_first in
  // [1e-6 s, t_max), growth in [1.01, 100] and t_tol in [1e-9 s, t_max] (bounds that keep the
  // search finite: at most log(t_max/t_first)/log(growth) steps and log2(t_max/t_tol) halvings).
  void validate(const char* where) const;
};

// Throws Error("WHERE: degrees ...") unless `degrees` is a non-empty non-decreasing list in
// kMinAtrmDegree..kMaxAtrmDegree.
void validate_atrm_degrees(const std::vector<int>& degrees, const char* where);

// [t_used, t_s] of one expansion: t = 0 is checked first only when `check_start` (its failure
// gives t_s = t_used = 0); t_s < 0 when every step up to t_max passed (t_used the last one).
struct TimeBracket {
  double t_used = 0, t_s = -1;
};
TimeBracket first_failing_time(const AtrmTimeSearch& search, bool check_start,
                               const std::function<bool(double)>& passes);

// k0 of the sound default start (paper §IV.D, our default): `k0` when given, else margin ·
// start_level (kDefaultMargin without a margin). Throws Error("atrm: ...") when the start's level
// is not verified (`why` says why) or k0 is at or above it.
double sound_start_k0(std::optional<double> start_level, const std::string& why,
                      std::optional<double> k0, std::optional<double> margin);

}  // namespace lyapkit
