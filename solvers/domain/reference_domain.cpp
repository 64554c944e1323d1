#include "solvers/domain/reference_domain.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <cmath>

#include "lib/error.h"
#include "solvers/flow/classify.h"

namespace lyapkit {

namespace {

constexpr const char* kWhere = "sample_reference_domain";

// The first n primes, the Halton bases.
std::vector<int> primes(int n) {
  std::vector<int> out;
  for (int p = 2; static_cast<int>(out.size()) < n; ++p) {
    bool prime = true;
    for (int q : out) prime = prime && p % q != 0;
    if (prime) out.push_back(p);
  }
  return out;
}

// Radical inverse of `index` in `base`, in [0, 1).
double radical_inverse(long index, int base) {
  double value = 0, scale = 1.0 / base;
  for (; index > 0; index /= base, scale /= base)
    value += scale * static_cast<double>(index % base);
  return value;
}

}  // namespace

void DomainSampleOptions::validate(const char* where) const {
  if (count < 1 || count > kMaxDomainSamples)
    throw Error(fmt::format("{}: count must be in [1, {}] sample points, got {}", where,
                            kMaxDomainSamples, count));
  for (double w : half_widths)
    if (!(w > 0 && std::isfinite(w)))
      throw Error(fmt::format("{}: half_widths must be finite numbers > 0, got {:g}", where, w));
  classify.validate(where);
}

std::vector<double> default_half_widths(const System& post, const Eigen::VectorXd& sep) {
  const CaptureEllipsoid e = capture_ellipsoid(post, sep, 1.0);
  const Eigen::MatrixXd p_inv = e.P.inverse();
  int ref = 0;
  double ref_width = 1.0;
  for (int i = 0; i < post.dimension(); ++i)
    if (const auto& period = post.states()[static_cast<size_t>(i)].period) {
      ref = i;
      ref_width = *period;
      break;
    }
  // The ellipsoid's half-width along state i is proportional to sqrt((P⁻¹)_ii).
  std::vector<double> out;
  for (int i = 0; i < post.dimension(); ++i)
    out.push_back(ref_width * std::sqrt(p_inv(i, i) / p_inv(ref, ref)));
  return out;
}

double DomainSample::settled_share() const {
  return count > 0 ? static_cast<double>(settled_count) / count : 0.0;
}

double DomainSample::box_volume() const { return (2.0 * half_widths).prod(); }

DomainSample sample_reference_domain(const System& post, const Eigen::VectorXd& sep,
                                     const DomainSampleOptions& options) {
  const int n = post.dimension();
  options.validate(kWhere);
  if (!options.half_widths.empty() && static_cast<int>(options.half_widths.size()) != n)
    throw Error(fmt::format("{}: half_widths must have one number per state ({}), got {}", kWhere,
                            n, options.half_widths.size()));
  post.require_state(sep, kWhere);
  if (!sep.allFinite()) throw Error(fmt::format("{}: the SEP is not finite", kWhere));
  const std::vector<double> widths =
      options.half_widths.empty() ? default_half_widths(post, sep) : options.half_widths;
  DomainSample sample;
  sample.center = sep;
  sample.half_widths = Eigen::Map<const Eigen::VectorXd>(widths.data(), n);
  sample.count = options.count;
  const std::vector<int> bases = primes(n);
  for (int j = 1; j <= options.count; ++j) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i)
      x[i] = sep[i] + (2.0 * radical_inverse(j, bases[static_cast<size_t>(i)]) - 1.0) *
                          widths[static_cast<size_t>(i)];
    const Outcome o = classify(post, sep, x, options.classify);
    bool on_sep = o.settled;
    for (int k : o.shifts) on_sep = on_sep && k == 0;
    sample.points.push_back(x);
    sample.settled.push_back(on_sep ? 1 : 0);
    sample.settled_count += on_sep ? 1 : 0;
  }
  std::vector<std::string> box;
  for (int i = 0; i < n; ++i) {
    const StateInfo& s = post.states()[static_cast<size_t>(i)];
    box.push_back(fmt::format("{} {:.6g} ± {:.6g}{}{}", s.name, sep[i],
                              widths[static_cast<size_t>(i)], s.unit.empty() ? "" : " ", s.unit));
  }
  sample.method = fmt::format(
      "reference domain by simulation: {} Halton points in the box {}, each simulated up to "
      "{:g} s and counted when it settles on the SEP itself",
      options.count, fmt::join(box, ", "), options.classify.t_max);
  return sample;
}

Coverage sample_coverage(const DomainSample& sample,
                         const std::function<bool(const Eigen::VectorXd&)>& inside) {
  if (!inside) throw Error("sample_coverage: no region given");
  int held = 0, strays = 0;
  for (size_t j = 0; j < sample.points.size(); ++j) {
    if (!inside(sample.points[j])) continue;
    (sample.settled[j] ? held : strays) += 1;
  }
  if (strays > 0)
    return {std::nullopt,
            fmt::format("no coverage: the region holds {} sample point(s) that do not settle on "
                        "the SEP, so it is not inside the domain ({})",
                        strays, sample.method)};
  if (sample.settled_count == 0)
    return {std::nullopt, fmt::format("no coverage: no sample point settles ({})", sample.method)};
  return {static_cast<double>(held) / sample.settled_count,
          fmt::format("share of the {} settled sample points inside the region ({})",
                      sample.settled_count, sample.method)};
}

}  // namespace lyapkit
