#include "solvers/emit/evaluator_codegen.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/lyapunov_region.h"
#include "lib/model_spec.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/units.h"
#include "lib/version.h"

namespace lyapkit {

namespace {

// Row polynomials of V = Σ_i x1^i p_i(x2): p_i's coefficients (index j), and those of p_i'.
struct Rows {
  std::vector<std::vector<std::string>> p, dp;
};

Rows print_rows(const Polynomial2& V, const CFamilyPrinter& pr) {
  const int m = V.degree();
  Rows rows;
  for (int i = 0; i <= m; ++i) {
    std::vector<std::string> p, dp;
    for (int j = 0; j <= m - i; ++j) {
      const double c = V.at(i, j);
      p.push_back(c == 0.0 ? "" : pr.literal(c));
      if (j > 0) dp.push_back(c == 0.0 ? "" : pr.literal(j * c));
    }
    rows.p.push_back(p);
    rows.dp.push_back(dp);
  }
  return rows;
}

bool all_zero(const std::vector<std::string>& coeffs) {
  for (const auto& c : coeffs)
    if (!c.empty()) return false;
  return true;
}

// The polynomials of one generated function, in the chosen scheme; remembers which squares
// (x1sq = x1*x1, x2sq = x2*x2) the function must declare.
struct Body {
  const CFamilyPrinter& pr;
  EvaluationScheme scheme;
  std::string text;
  bool x1sq = false, x2sq = false;

  std::string poly(const std::string& var, const std::vector<std::string>& coeffs) {
    if (scheme == EvaluationScheme::kHorner || !CFamilyPrinter::uses_square(coeffs))
      return pr.horner(var, coeffs);
    (var == "x1" ? x1sq : x2sq) = true;
    return pr.horner2(var, var + "sq", coeffs);
  }

  // "  const double p3 = ...;" for every nonzero row; returns the names ("" for a zero row).
  std::vector<std::string> declare(const char* prefix,
                                   const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::string> names;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (all_zero(rows[i])) {
        names.emplace_back();
        continue;
      }
      names.push_back(fmt::format("{}{}", prefix, i));
      text += fmt::format("  const {} {} = {};\n", pr.real(), names.back(), poly("x2", rows[i]));
    }
    return names;
  }

  // The function's statements after x1, x2 (from the expressions given) and the squares it uses.
  std::string finish(const std::string& n) const { return finish(n + "_x1(delta)", "omega"); }
  std::string finish(const std::string& x1, const std::string& x2) const {
    std::string head =
        fmt::format("  const {0} x1 = {1};\n  const {0} x2 = {2};\n", pr.real(), x1, x2);
    if (x1sq) head += fmt::format("  const {} x1sq = x1*x1;\n", pr.real());
    if (x2sq) head += fmt::format("  const {} x2sq = x2*x2;\n", pr.real());
    return head + text;
  }
};

// i·p_i for i ≥ 1 (names of rows, "" for a zero row): the coefficients of dV/dx1 in x1^(i−1).
std::vector<std::string> index_times(const std::vector<std::string>& p, const CFamilyPrinter& pr) {
  std::vector<std::string> ip;
  for (size_t i = 1; i < p.size(); ++i)
    ip.push_back(p[i].empty() ? ""
                 : i == 1     ? p[i]
                              : pr.literal(static_cast<double>(i)) + "*" + p[i]);
  return ip;
}

// The statements of V and, with three targets, its gradient, from the rows: targets[0] receives
// V ("return " in a scalar function; "" leaves V out), targets[1] and targets[2] dV/dx1 and
// dV/dx2; p_i are shared by V and dV/dx1.
Body v_statements(const CFamilyPrinter& pr, EvaluationScheme scheme, const Rows& rows,
                  const std::vector<std::string>& targets) {
  Body body{pr, scheme, "", false, false};
  std::vector<std::vector<std::string>> p_rows = rows.p;
  if (targets[0].empty()) p_rows.front().clear();  // p_0 is in V only
  const std::vector<std::string> p = body.declare("p", p_rows);
  if (targets.size() == 3) {
    const std::vector<std::string> dp = body.declare("dp", rows.dp);
    body.text += fmt::format("  {}{};\n", targets[1], body.poly("x1", index_times(p, pr)));
    body.text += fmt::format("  {}{};\n", targets[2], body.poly("x1", dp));
  }
  if (!targets[0].empty()) body.text += fmt::format("  {}{};\n", targets[0], body.poly("x1", p));
  return body;
}

// `text` with every line indented by `extra` more spaces.
std::string indented(const std::string& text, int extra) {
  const std::string pad(static_cast<size_t>(extra), ' ');
  std::string out;
  size_t begin = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    const size_t stop = end == std::string::npos ? text.size() : end + 1;
    out += pad + text.substr(begin, stop - begin);
    begin = stop;
  }
  return out;
}

// The states a batch function treats at once: their x1 first (the wrap branches), then V over
// them in a loop without a branch, which gcc -O3 vectorises.
constexpr int kBatchBlock = 64;

// NAME_<what>_batch(n, delta, omega, outputs): the loop over blocks of kBatchBlock states
// around `body`'s statements, with x1 = x1s[k] and x2 = omega[b + k].
std::string batch_function(const CFamilyPrinter& pr, const std::string& n, const std::string& what,
                           const std::string& outputs, const Body& body) {
  const std::string real = pr.real(), size = std::string(pr.std_prefix()) + "size_t";
  std::string out = pr.function_head(
      "void", n + "_" + what + "_batch",
      fmt::format("{0} n, const {1}* delta, const {1}* omega, {2}", size, real, outputs));
  out += fmt::format(
      " {{\n"
      "  {0} x1s[{2}];\n"
      "  {1} b, k, m;\n"
      "  for (b = 0; b < n; b += {2}) {{\n"
      "    m = n - b < {2} ? n - b : {2};\n"
      "    for (k = 0; k < m; ++k) x1s[k] = {3}_x1(delta[b + k]);\n"
      "    for (k = 0; k < m; ++k) {{\n",
      real, size, kBatchBlock, n);
  return out + indented(body.finish("x1s[k]", "omega[b + k]"), 4) + "    }\n  }\n}\n";
}

// "delta (rad)", "x1" (no unit).
std::string state_text(const StateInfo& state) {
  return state.unit.empty() ? state.name : fmt::format("{} ({})", state.name, state.unit);
}

// The banner's warning of a header without a certified region ("" with one).
std::string sampled_warning(const std::optional<CertifiedRegionSpec>& certified,
                            const std::string& n) {
  if (certified) return "";
  return fmt::format(
      " * WARNING: SAMPLED REGION, NOT PROVED. {0}_is_inside_sampled checks V on samples of the\n"
      " * segment from the SEP (lyapkit codegen --uncertified); no interval proof backs it, and\n"
      " * states it accepts may lose synchronism. A controller's reset decision should use the\n"
      " * certified header's {0}_is_inside (lyapkit codegen without --uncertified).\n *\n",
      n);
}

// The banner's row of the decision NAME_is_inside(args) (certified) or NAME_is_inside_sampled,
// its name column `width` + the name's length wide.
std::string decision_rows(const EvaluatorSpec& spec, const std::string& args, size_t width) {
  const std::string& n = spec.name;
  if (spec.certified)
    return fmt::format(" *   {:<{}}{}_is_inside_certified (the proved region)\n",
                       n + "_is_inside(" + args + ")", n.size() + width, n);
  return fmt::format(
      " *   {0}_is_inside_sampled({1})  V <= {0}_critical_level from the SEP to the state,\n"
      " *{2:{3}}SAMPLED, NOT PROVED (see the warning below)\n",
      n, args, "", width + 6);
}

// `var` wrapped to (−period/2, period/2] (the operations of shifted_coordinate).
std::string wrap_statement(const CFamilyPrinter& pr, const std::string& var, double period) {
  const std::string half = pr.literal(period / 2), full = pr.literal(period);
  return fmt::format("  if ({0} > {1} || {0} <= -{1}) {0} -= {2}*{3};\n", var, half, full,
                     pr.ceil_call(fmt::format("({} - {})/{}", var, half, full)));
}

// The banner's rows of inputs and model parameters, aligned.
std::string banner_table(const std::vector<std::pair<std::string, std::string>>& rows,
                         const std::vector<std::pair<std::string, std::string>>& parameters) {
  size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  for (const auto& r : parameters) width = std::max(width, r.first.size());
  std::string b;
  for (const auto& r : rows) b += fmt::format(" *   {:<{}}  {}\n", r.first, width, r.second);
  if (!parameters.empty()) {
    b += " * Model parameters:\n";
    for (const auto& r : parameters)
      b += fmt::format(" *   {:<{}}  {}\n", r.first, width, r.second);
  }
  return b;
}

// The banner, a comment of `body` (its lines after "/*"): every text in it, a model file's
// included, goes through comment_text.
std::string banner_comment(const std::string& body) {
  return "/*" +
         comment_text(fmt::format(" Generated by lyapkit {} — do not edit.\n *\n", kVersion) +
                      body) +
         " */\n";
}

// Unique per name (case kept), language and precision: a C and a C++ header, or abc and ABC,
// can be included together.
std::string include_guard(const std::string& name, const CodegenOptions& options) {
  return fmt::format("LYAPKIT_EVALUATOR_{}_{}_{}_H", name,
                     options.language == CodegenLanguage::kC ? "C99" : "CPP17",
                     options.precision == CodegenPrecision::kDouble ? "DOUBLE" : "FLOAT");
}

// NAME_exponent: the range test on the exponent bits (|x| < 2^k ⇔ biased exponent < bias + k;
// inf and NaN have the largest exponent). Integer operations: -ffast-math cannot assume them
// away.
std::string exponent_function(const CFamilyPrinter& pr, const std::string& n) {
  const bool is_double = pr.precision() == CodegenPrecision::kDouble;
  std::string out =
      "\n/* The biased exponent of x, from its bits (inf and NaN have the largest). */\n";
  out += pr.function_head("int", n + "_exponent", std::string(pr.real()) + " x") + " {\n";
  out += fmt::format(
      "  {0} bits;\n  {1}memcpy(&bits, &x, sizeof bits);\n  return (int)((bits >> {2}) & "
      "{3}u);\n}}\n",
      pr.bits_type(), pr.std_prefix(), is_double ? 52 : 23, is_double ? "0x7ff" : "0xff");
  return out;
}

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) throw Error(fmt::format("codegen: {} must be finite, got {}", what, v));
}

// True when log2 of the largest term of V and of its gradient (α_i·c) at |y_i| < 2^e_i, plus
// log2 of the number of terms (a bound on log2 of every partial sum the header computes), is at
// most the type's largest exponent less 16.
bool fits(const std::vector<Polynomial::Term>& terms, const std::vector<int>& e, bool is_double) {
  double worst = -1e300;
  for (const auto& [alpha, c] : terms) {
    double size =
        std::log2(std::abs(c) * std::max(1, *std::max_element(alpha.begin(), alpha.end())));
    for (size_t i = 0; i < e.size(); ++i) size += alpha[i] * e[i];
    worst = std::max(worst, size);
  }
  return worst + std::log2(static_cast<double>(terms.size()) + 1) <= (is_double ? 1024 : 128) - 16;
}

// Throws Error unless the certified region r has a finite level and a grid of `dim` states
// (finite corners, steps h > 0, n > 0 cells each) with one entry of `cells` per cell.
void check_grid(const CertifiedRegionSpec& r, size_t dim) {
  require_finite(r.level, "the certified region");
  size_t count = 1;
  bool grid_ok = r.min.size() == dim && r.h.size() == dim && r.n.size() == dim;
  for (size_t d = 0; grid_ok && d < dim; ++d) {
    require_finite(r.min[d], "the certified region");
    require_finite(r.h[d], "the certified region");
    grid_ok = r.n[d] > 0 && r.h[d] > 0;
    count *= grid_ok ? static_cast<size_t>(r.n[d]) : 0;
  }
  if (!grid_ok || r.cells.size() != count)
    throw Error("codegen: the certified region's grid is inconsistent (a bug)");
}

// The constants of the certified region r of `dim` states (NAME_certified_level, the grid and
// the bitmap NAME_certified_cells), after a comment naming the coordinates; `min_names` are the
// names of the grid's lower corner.
std::string certified_constants(const CertifiedRegionSpec& r, size_t dim, const std::string& n,
                                const std::vector<std::string>& min_names,
                                const std::string& coordinates, const CFamilyPrinter& pr) {
  check_grid(r, dim);
  std::string out = "\n/* The certified region (lyapkit certify; see the banner): V <= ";
  out += n + "_certified_level inside B, a union of grid cells\n * in " + coordinates + ". */\n";
  // Rounded down to the header's type: the constant never exceeds the certified level.
  double level = r.level;
  if (pr.precision() == CodegenPrecision::kFloat &&
      static_cast<double>(static_cast<float>(level)) > level)
    level = static_cast<double>(std::nextafter(static_cast<float>(level), 0.0f));
  out += pr.real_constant(n + "_certified_level", level);
  for (size_t d = 0; d < dim; ++d) out += pr.real_constant(min_names[d], r.min[d]);
  for (size_t d = 0; d < dim; ++d)
    out += pr.real_constant(fmt::format("{}_certified_h{}", n, d + 1), r.h[d]);
  for (size_t d = 0; d < dim; ++d)
    out += pr.int_constant(fmt::format("{}_certified_n{}", n, d + 1), r.n[d]);
  const size_t bytes = (r.cells.size() + 7) / 8;
  if (dim == 2)
    out += fmt::format(
        "/* Bit k = i*{}_certified_n2 + j (byte k/8, bit k%8): cell (i, j) is in B. */\n", n);
  else
    out += fmt::format(
        "/* Bit k (byte k/8, bit k%8) of cell (i1, .., i{0}), k = (..(i1*{1}_certified_n2 + i2)..)"
        "*{1}_certified_n{0} + i{0}: in B. */\n",
        dim, n);
  out += fmt::format("static const unsigned char {}_certified_cells[{}] = {{", n, bytes);
  for (size_t b = 0; b < bytes; ++b) {
    unsigned v = 0;
    for (size_t k = 0; k < 8 && 8 * b + k < r.cells.size(); ++k)
      if (r.cells[8 * b + k]) v |= 1u << k;
    out += fmt::format("{}{}{}", b % 16 == 0 ? "\n  " : " ", v, b + 1 < bytes ? "," : "");
  }
  return out + "\n};\n";
}

// The segment test's constants and helper, before the function that uses them: the domain D
// of the level search, the binomials of the Bernstein conversion and NAME_segment_split (the
// de Casteljau halving of lib/lyapunov_region.cpp).
std::string segment_helpers(const CFamilyPrinter& pr, const std::string& n, int m,
                            const std::vector<double>& domain) {
  std::vector<double> bp, bq;
  for (int i = 0; i <= m; ++i) bp.push_back(binomial(m, i));
  for (int i = 0; i <= m - 2; ++i) bq.push_back(binomial(m - 2, i));
  const std::string real = pr.real();
  std::string out = "\n/* The domain the critical level was searched on: y^T D y <= 1. */\n";
  out += pr.real_array_constant(n + "_domain", domain);
  out += "/* C(m, i) and C(m - 2, i): the Bernstein conversion of the segment test. */\n";
  out += pr.real_array_constant(n + "_segment_binomial_p", bp);
  out += pr.real_array_constant(n + "_segment_binomial_q", bq);
  out +=
      "\n/* de Casteljau at 1/2: the Bernstein coefficients of b (degree d) on both halves. */\n";
  out += pr.function_head("void", n + "_segment_split",
                          fmt::format("const {0}* b, int d, {0}* left, {0}* right, {0}* w", real));
  out += fmt::format(
      " {{\n"
      "  int i, k;\n"
      "  for (i = 0; i <= d; ++i) w[i] = b[i];\n"
      "  left[0] = w[0];\n"
      "  right[d] = w[d];\n"
      "  for (k = 1; k <= d; ++k) {{\n"
      "    for (i = 0; i <= d - k; ++i) w[i] = (w[i] + w[i + 1])*{};\n"
      "    left[k] = w[0];\n"
      "    right[d - k] = w[d - k];\n"
      "  }}\n}}\n",
      pr.literal(0.5));
  return out;
}

// The statements of segment_verdict (lib/lyapunov_region.h) on v[0..m], operation for operation:
// return 1 for kInside, 0 otherwise. Declares st, w, b, dp, top, nodes, next, clear; uses i, k.
std::string segment_statements(const std::string& n, int m) {
  const int d = m - 2, width = 2 * m;
  return fmt::format(
      "  for (i = 0; i <= {m}; ++i) st[i] = v[i];\n"
      "  st[0] -= {n}_critical_level;\n"
      "  for (i = 0; i <= {d}; ++i) st[{m1} + i] = v[i + 2];\n"
      "  for (i = 0; i <= {m}; ++i) st[i] /= {n}_segment_binomial_p[i];\n"
      "  for (k = 1; k <= {m}; ++k)\n"
      "    for (i = {m}; i >= k; --i) st[i] += st[i - 1];\n"
      "  for (i = 0; i <= {d}; ++i) st[{m1} + i] /= {n}_segment_binomial_q[i];\n"
      "  for (k = 1; k <= {d}; ++k)\n"
      "    for (i = {d}; i >= k; --i) st[{m1} + i] += st[{m} + i];\n"
      "  dp[0] = 0;\n"
      "  top = 1;\n"
      "  nodes = 0;\n"
      "  while (top > 0) {{\n"
      "    --top;\n"
      "    for (i = 0; i < {w}; ++i) b[i] = st[{w}*top + i];\n"
      "    if (++nodes > {nodes}) return 0;\n"
      "    if (!(b[0] <= 0) || !(b[{m}] <= 0)) return 0;\n"
      "    if (!(b[{m1}] > 0) || !(b[{m1} + {d}] > 0)) return 0;\n"
      "    clear = 1;\n"
      "    for (i = 0; i <= {m}; ++i) clear = clear && b[i] <= 0;\n"
      "    for (i = 0; i <= {d}; ++i) clear = clear && b[{m1} + i] > 0;\n"
      "    if (clear) continue;\n"
      "    next = dp[top] + 1;\n"
      "    if (next > {depth}) return 0;\n"
      "    {n}_segment_split(b, {m}, st + {w}*(top + 1), st + {w}*top, w);\n"
      "    {n}_segment_split(b + {m1}, {d}, st + {w}*(top + 1) + {m1}, st + {w}*top + {m1}, w);\n"
      "    dp[top] = dp[top + 1] = next;\n"
      "    top += 2;\n"
      "  }}\n"
      "  return 1;\n}}\n",
      fmt::arg("m", m), fmt::arg("m1", m + 1), fmt::arg("d", d), fmt::arg("w", width),
      fmt::arg("n", n), fmt::arg("nodes", kSegmentNodes), fmt::arg("depth", kSegmentDepth));
}

// The declarations segment_statements needs.
std::string segment_locals(const CFamilyPrinter& pr, int m) {
  return fmt::format(
      "  {0} st[{1}], w[{2}], b[{3}];\n"
      "  int dp[{4}];\n"
      "  int top, nodes, next, clear;\n",
      pr.real(), 2 * m * (kSegmentDepth + 1), m + 1, 2 * m, kSegmentDepth + 1);
}

// The comment above the segment test.
std::string segment_comment(const std::string& n, const char* y) {
  return fmt::format(
      "\n/* Inside the estimated stability domain as the level search sampled it (not a proof):\n"
      " * {1} within {0}_domain (y^T D y <= 1: where the level was searched), and\n"
      " * V <= {0}_critical_level and V > 0 on the whole segment from the SEP to the state (the\n"
      " * origin's star-shaped part of {{V <= c}}; a truncated V dips below c, and below 0, far\n"
      " * outside it). V(s y) - c and V(s y)/s^2 in Bernstein form on [0, 1], halved depth first\n"
      " * until their coefficients show both, an end violates one, or the budget runs out (then\n"
      " * 0): at most {2} subintervals down to width 2^-{3}, each O(degree^2) operations. */\n",
      n, y, kSegmentNodes, kSegmentDepth);
}

// The segment test needs V of degree >= 2 without terms of degree 0 and 1.
void require_segment_test(const Polynomial& V) {
  if (V.degree() < 2) throw Error("codegen: the segment test needs a V of degree >= 2");
  for (const auto& t : V.terms())
    if (total_degree(t.alpha) < 2)
      throw Error(fmt::format(
          "codegen: V must vanish to second order at the SEP for the segment test, but it has a "
          "term of degree {} ({})",
          total_degree(t.alpha), t.value));
}

using Monomials = std::vector<Polynomial::Term>;

// ∂p/∂x_i of the monomials.
Monomials derivative(const Monomials& p, size_t i) {
  Monomials d;
  for (const auto& [alpha, c] : p) {
    if (alpha[i] == 0) continue;
    MultiIndex beta = alpha;
    --beta[i];
    d.push_back({beta, alpha[i] * c});
  }
  return d;
}

// Σ c x^α in nested Horner form: in x{k+1} with coefficients of the same form in x{k+2}, ...
// "" for no terms.
std::string nested_horner(const Monomials& terms, size_t k, const CFamilyPrinter& pr) {
  if (terms.empty()) return "";
  if (k == terms.front().alpha.size()) return pr.literal(terms.front().value);  // one term
  int top = 0;
  for (const auto& t : terms) top = std::max(top, t.alpha[k]);
  std::vector<Monomials> rows(static_cast<size_t>(top) + 1);
  for (const auto& t : terms) rows[static_cast<size_t>(t.alpha[k])].push_back(t);
  std::vector<std::string> coeffs;
  for (const auto& row : rows) coeffs.push_back(nested_horner(row, k + 1, pr));
  return pr.horner(fmt::format("x{}", k + 1), coeffs);
}

std::string nested_horner(const Monomials& terms, const CFamilyPrinter& pr) {
  const std::string e = nested_horner(terms, 0, pr);
  return e.empty() ? pr.literal(0.0) : e;
}

// The states of V, the equilibrium and the states' infos agree (every public entry point).
void check_states(const EvaluatorSpec& spec) {
  const int n = spec.V.dimension();
  if (n < 1) throw Error("codegen: the polynomial V is empty");
  if (spec.equilibrium.size() != n || static_cast<int>(spec.states.size()) != n)
    throw Error(
        fmt::format("codegen: V has {} states but the equilibrium {} and the states {} numbers", n,
                    spec.equilibrium.size(), spec.states.size()));
  for (Eigen::Index i = 0; i < spec.equilibrium.size(); ++i)
    require_finite(spec.equilibrium[i], "the equilibrium");
}

// y (shifted coordinates) in a cell of B, by the header's operations: u_d = (y_d − min_d)/h_d in
// [0, n_d), k = (..(u_1 n_2 + u_2)..) n_n + u_n, bit k. Throws as check_grid.
bool in_certified_cell(const CertifiedRegionSpec& r, const double* y, size_t dim) {
  check_grid(r, dim);
  size_t k = 0;
  for (size_t d = 0; d < r.n.size(); ++d) {
    const double u = (y[d] - r.min[d]) / r.h[d];
    if (!(u >= 0 && u < r.n[d])) return false;
    k = k * static_cast<size_t>(r.n[d]) + static_cast<size_t>(u);
  }
  return r.cells[k] != 0;
}

// The header's parameters: "double delta, double omega" (2 states) or "const double x[n]".
std::string params(const EvaluatorSpec& spec, const CFamilyPrinter& pr) {
  const int dim = spec.V.dimension();
  if (dim == 2) return fmt::format("{0} delta, {0} omega", pr.real());
  return fmt::format("const {} x[{}]", pr.real(), dim);
}

// The arguments that pass the parameters on: "delta, omega" or "x".
const char* args(const EvaluatorSpec& spec) {
  return spec.V.dimension() == 2 ? "delta, omega" : "x";
}

// The banner's rows of the inputs and of the states' geometry (2 states: delta's SEP, wrap and
// range, omega's range; n states: the equilibrium, the periodic states and the one range).
std::vector<std::pair<std::string, std::string>> banner_rows(const EvaluatorSpec& spec,
                                                             const CFamilyPrinter& pr,
                                                             const EvaluatorRange& range,
                                                             const std::string& periodic) {
  const int dim = spec.V.dimension();
  std::vector<std::pair<std::string, std::string>> rows;
  if (spec.model) rows.emplace_back("model", spec.model->name);
  if (dim != 2) {
    std::string states;
    for (int i = 0; i < dim; ++i)
      states += fmt::format("{}x[{}] = {}", i ? ", " : "", i, state_text(spec.states[i]));
    rows.emplace_back("states", states);
  }
  rows.emplace_back("method", spec.method);
  rows.emplace_back("degree", std::to_string(spec.V.degree()));
  rows.insert(rows.end(), spec.inputs.begin(), spec.inputs.end());
  rows.emplace_back("critical level", fmt::format("{}", spec.level));
  // "LHS < 2^e = BOUND UNIT", with the wrap's error when a state is periodic.
  const auto range_text = [&](const char* lhs, size_t i, const std::string& unit, bool wrap) {
    return fmt::format("{} < 2^{} = {}{u}{}", lhs, range.exponents[i], range.bounds[i],
                       wrap ? fmt::format(" (wrap error <= {:.2g}{})", range.wrap_error, unit) : "",
                       fmt::arg("u", unit));
  };
  if (dim == 2) {
    const bool wrap = spec.states[0].period.has_value();
    // The units of the two states (the built-in's rad and rad/s).
    const auto unit = [&](size_t i, const char* gfl) {
      const std::string& u = spec.model ? spec.states[i].unit : gfl;
      return u.empty() ? u : " " + u;
    };
    rows.emplace_back("sep delta", fmt::format("{}{}", spec.equilibrium[0], unit(0, "rad")));
    rows.emplace_back("wrap", wrap ? "yes" : "no");
    rows.emplace_back("delta range", range_text("|delta - sep delta|", 0, unit(0, "rad"), wrap));
    rows.emplace_back("omega range", range_text("|omega|", 1, unit(1, "rad/s"), false));
  } else {
    std::string eq;
    for (int i = 0; i < dim; ++i) eq += fmt::format("{}{}", i ? ", " : "", spec.equilibrium[i]);
    rows.emplace_back("equilibrium", eq);
    rows.emplace_back("periodic", periodic.empty() ? "none" : periodic);
    rows.emplace_back("range", range_text("|x[i] - equilibrium[i]|", 0, "", !periodic.empty()));
  }
  rows.emplace_back("language", fmt::format("{}, {}", pr.language_name(), pr.real()));
  return rows;
}

// The banner: what V is of, the functions and their coordinates (2 states: x1 = δ − δ_s,
// wrapped to (−π, π] when the first state is periodic, and x2 = ω; n states: y = x −
// equilibrium, each periodic state wrapped), then banner_rows.
std::string banner(const EvaluatorSpec& spec, const CodegenOptions& options,
                   const CFamilyPrinter& pr, const EvaluatorRange& range) {
  const std::string& n = spec.name;
  const int dim = spec.V.dimension();
  std::string periodic, b;
  for (const auto& s : spec.states)
    if (s.period)
      periodic += fmt::format("{}{} (period {})", periodic.empty() ? "" : ", ", s.name, *s.period);
  const std::string inside = decision_rows(spec, args(spec), dim == 2 ? 29 : 19);
  if (dim == 2) {
    const bool wrap = spec.states[0].period.has_value();
    const std::string of =
        spec.model ? fmt::format("model {}\n *   ({})", spec.model->name, spec.model->description)
                   : "the GFL converter's PLL";
    const std::string inputs =
        spec.model ? fmt::format("the model's states: delta = {}, omega = {}",
                                 state_text(spec.states[0]), state_text(spec.states[1]))
                   : "absolute PLL coordinates: delta in rad, omega in rad/s";
    b = fmt::format(
        " * Lyapunov function V of {of} ({} V, {} {}), SPEC §7.\n"
        " *   {n}_value(delta, omega)         V\n"
        " *   {n}_gradient(delta, omega, g)   g = (dV/d delta, dV/d omega)\n"
        " *   {n}_value_gradient(...)         both, sharing the Horner rows\n"
        " *   {n}_value_batch(n, delta, omega, value)               V of n states (arrays)\n"
        " *   {n}_gradient_batch(n, delta, omega, g_delta, g_omega) their gradients\n"
        "{inside}"
        " *   {n}_in_range(delta, omega)      finite and within the ranges below\n"
        " * Inputs are {inputs}; V is a polynomial\n"
        " * in x1 = delta - {n}_sep_delta{} and x2 = omega ({}).\n",
        spec.method, pr.language_name(), pr.real(),
        wrap         ? " wrapped to (-pi, pi]"
        : spec.model ? " (not wrapped)"
                     : " (not wrapped: --no-wrap)",
        options.scheme == EvaluationScheme::kHorner ? "nested Horner"
                                                    : "nested second-order Horner",
        fmt::arg("n", n), fmt::arg("of", of), fmt::arg("inputs", inputs),
        fmt::arg("inside", inside));
  } else {
    b = fmt::format(
        " * Lyapunov function V of model {} ({} states; {} V, {} {}), SPEC §7:\n"
        " *   {}\n"
        " *   {n}_value(x)          V\n"
        " *   {n}_gradient(x, g)    g[i] = dV/dx[i]\n"
        "{inside}"
        " *   {n}_in_range(x)       finite and within {n}_range of the SEP\n"
        " * x holds the absolute states, in order and in the model's units; V is a polynomial\n"
        " * in y = x - {n}_equilibrium{} (nested Horner).\n",
        spec.model->name, dim, spec.method, pr.language_name(), pr.real(), spec.model->description,
        periodic.empty() ? "" : ", periodic states wrapped to (-P/2, P/2]", fmt::arg("n", n),
        fmt::arg("inside", inside));
  }
  b += fmt::format(
      " * {n}{} is 0 outside {n}_in_range (NaN, inf, huge states; also under\n"
      " * -ffast-math); {n}_value and {n}_gradient are unspecified there.\n *\n{}",
      spec.certified ? "_is_inside" : "_is_inside_sampled", sampled_warning(spec.certified, n),
      fmt::arg("n", n));
  return banner_comment(b + banner_table(banner_rows(spec, pr, range, periodic), spec.parameters));
}

// V's functions of the 2-argument header from its Horner rows (options.scheme): NAME_value,
// NAME_value_gradient, NAME_gradient and the batch forms.
std::string row_functions(const EvaluatorSpec& spec, const CodegenOptions& options,
                          const CFamilyPrinter& pr) {
  const std::string& n = spec.name;
  const std::string real = pr.real(), xs = params(spec, pr);
  const Rows rows = print_rows(dense2(spec.V, "codegen"), pr);
  std::string out = "\n/* V(delta, omega) = sum_i x1^i p_i(x2). */\n";
  out += pr.function_head(real, n + "_value", xs) + " {\n";
  out += v_statements(pr, options.scheme, rows, {"return "}).finish(n) + "}\n";

  out += "\n/* Returns V and sets g = (dV/d delta, dV/d omega); p_i shared by V and dV/dx1. */\n";
  out += pr.function_head(real, n + "_value_gradient", xs + ", " + real + " g[2]") + " {\n";
  out +=
      v_statements(pr, options.scheme, rows, {"return ", "g[0] = ", "g[1] = "}).finish(n) + "}\n";

  out += "\n/* g = (dV/d delta, dV/d omega). */\n";
  out += pr.function_head("void", n + "_gradient", xs + ", " + real + " g[2]") + " {\n";
  out += fmt::format("  (void){}_value_gradient(delta, omega, g);\n}}\n", n);

  // The batch forms: the same statements per state, so the same numbers as a call each.
  out += fmt::format(
      "\n/* value[i] = {0}_value(delta[i], omega[i]) for i < n (the same numbers but under\n"
      " * -ffast-math), in a loop that gcc -O3 vectorises: x1 of {1} states, then V over them. "
      "*/\n",
      n, kBatchBlock);
  out += batch_function(pr, n, "value", real + "* value",
                        v_statements(pr, options.scheme, rows, {"value[b + k] = "}));
  out += fmt::format(
      "\n/* (g_delta[i], g_omega[i]) = {}_gradient(delta[i], omega[i]) for i < n, likewise. */\n",
      n);
  return out + batch_function(pr, n, "gradient", fmt::format("{0}* g_delta, {0}* g_omega", real),
                              v_statements(pr, options.scheme, rows,
                                           {"", "g_delta[b + k] = ", "g_omega[b + k] = "}));
}

// V's functions of the array header: NAME_polynomial (V at shifted states, nested Horner),
// NAME_value and NAME_gradient.
std::string nested_functions(const EvaluatorSpec& spec, const CFamilyPrinter& pr) {
  const std::string& n = spec.name;
  const std::string real = pr.real(), xs = params(spec, pr);
  const int dim = spec.V.dimension();
  std::string locals;
  for (int i = 0; i < dim; ++i) locals += fmt::format("  const {} x{} = y[{}];\n", real, i + 1, i);
  const Monomials V = spec.V.terms();
  std::string out =
      "\n/* V at shifted states y: nested Horner in x1 = y[0], then x2 = y[1], ... */\n";
  out += pr.function_head(real, n + "_polynomial", fmt::format("const {} y[{}]", real, dim)) +
         " {\n" + locals + fmt::format("  return {};\n}}\n", nested_horner(V, pr));

  out += "\n/* V(x). */\n";
  out += pr.function_head(real, n + "_value", xs) + " {\n";
  out += fmt::format("  {0} y[{1}];\n  {2}_shift(x, y);\n  return {2}_polynomial(y);\n}}\n", real,
                     dim, n);

  out += "\n/* g[i] = dV/dx[i]. */\n";
  out += pr.function_head("void", n + "_gradient", fmt::format("{}, {} g[{}]", xs, real, dim)) +
         " {\n";
  out += fmt::format("  {} y[{}];\n", real, dim);
  out += fmt::format("  {}_shift(x, y);\n", n) + locals;
  for (int i = 0; i < dim; ++i)
    out +=
        fmt::format("  g[{}] = {};\n", i, nested_horner(derivative(V, static_cast<size_t>(i)), pr));
  return out + "}\n";
}

// The header's constants after NAME_critical_level and its functions up to the decision: the
// range test NAME_in_range, the shifted states (2 states: NAME_x1 = delta − delta_s; n states:
// NAME_shift, y = x − equilibrium), each periodic state wrapped by the operations of
// shifted_coordinate (lib/lyapunov_region.h), and V's functions.
std::string functions(const EvaluatorSpec& spec, const CodegenOptions& options,
                      const CFamilyPrinter& pr, const EvaluatorRange& range) {
  const std::string& n = spec.name;
  const std::string real = pr.real(), xs = params(spec, pr);
  const int dim = spec.V.dimension();
  const int bias = pr.precision() == CodegenPrecision::kDouble ? 1023 : 127;
  const std::string in_range = pr.function_head(pr.bool_type(), n + "_in_range", xs) + " {\n";
  std::string out;
  if (dim == 2) {
    const bool wrap = spec.states[0].period.has_value();
    out = pr.real_constant(n + "_sep_delta", spec.equilibrium[0]);
    out += pr.int_constant(n + "_degree", spec.V.degree());
    out += pr.real_constant(n + "_delta_range", range.bounds[0]);
    out += pr.real_constant(n + "_omega_range", range.bounds[1]);
    out += exponent_function(pr, n);
    out += fmt::format(
        "\n/* 1 when delta and omega are finite, |delta - {0}_sep_delta| < {0}_delta_range and\n"
        " * |omega| < {0}_omega_range (read from the exponent bits: holds under -ffast-math). "
        "*/\n{1}"
        "  return {0}_exponent(delta) < {2} && {0}_exponent(delta - {0}_sep_delta) < {3} &&\n"
        "         {0}_exponent(omega) < {4};\n}}\n",
        n, in_range, 2 * bias + 1, bias + range.exponents[0], bias + range.exponents[1]);
    out += fmt::format("\n/* x1 = delta - delta_s{}. */\n",
                       wrap ? ", wrapped to (-pi, pi]" : " (not wrapped)");
    out += pr.function_head(real, n + "_x1", real + " delta") + " {\n";
    out += wrap ? fmt::format("  {} x1 = delta - {}_sep_delta;\n", real, n) +
                      wrap_statement(pr, "x1", 2 * kPi) + "  return x1;\n}\n"
                : fmt::format("  return delta - {}_sep_delta;\n}}\n", n);
    return out + row_functions(spec, options, pr);
  }
  out = pr.int_constant(n + "_degree", spec.V.degree());
  out += pr.int_constant(n + "_states", dim);
  out += pr.real_constant(n + "_range", range.bounds[0]);
  out += pr.real_array_constant(
      n + "_equilibrium",
      std::vector<double>(spec.equilibrium.data(), spec.equilibrium.data() + dim));
  out += exponent_function(pr, n);
  out += fmt::format(
      "\n/* 1 when every x[i] is finite and |x[i] - {0}_equilibrium[i]| < {0}_range (read from\n"
      " * the exponent bits: holds under -ffast-math). */\n{1}"
      "  int i;\n"
      "  for (i = 0; i < {2}; ++i)\n"
      "    if (!({0}_exponent(x[i]) < {3} && {0}_exponent(x[i] - {0}_equilibrium[i]) < {4}))\n"
      "      return 0;\n"
      "  return 1;\n}}\n",
      n, in_range, dim, 2 * bias + 1, bias + range.exponents[0]);
  out += fmt::format("\n/* y = x - {}_equilibrium{}. */\n", n,
                     range.wrap_error > 0 ? ", periodic states wrapped to (-P/2, P/2]" : "");
  out +=
      pr.function_head("void", n + "_shift", fmt::format("{}, {} y[{}]", xs, real, dim)) + " {\n";
  for (int i = 0; i < dim; ++i) {
    out += fmt::format("  y[{0}] = x[{0}] - {1}_equilibrium[{0}];\n", i, n);
    if (spec.states[i].period)
      out += wrap_statement(pr, fmt::format("y[{}]", i), *spec.states[i].period);
  }
  return out + "}\n" + nested_functions(spec, pr);
}

// The statements that set y, the shifted state: y[0] = NAME_x1(delta), y[1] = omega (2 states)
// or NAME_shift(x, y).
std::string shift_statements(const EvaluatorSpec& spec) {
  if (spec.V.dimension() == 2)
    return fmt::format("  y[0] = {}_x1(delta);\n  y[1] = omega;\n", spec.name);
  return fmt::format("  {}_shift(x, y);\n", spec.name);
}

// NAME_is_inside_sampled: LyapunovRegion::contains (lib/lyapunov_region.h) operation for
// operation, so the same decisions in double: the domain, the degree-k parts v[k] = V_k(y) from
// the powers of the states (pw[i][k] = y_i^k; 2 states: p1, p2) in the library's order of
// summation (2 states: RayPolynomial2's, each v[k] in ascending powers of x1; n states:
// RayPolynomial's, by degree, graded order), then segment_verdict's Bernstein test.
std::string sampled_region(const EvaluatorSpec& spec, const CFamilyPrinter& pr) {
  const std::string& n = spec.name;
  const int dim = spec.V.dimension(), m = spec.V.degree();
  const bool two = dim == 2;
  std::string out = segment_helpers(pr, n, m, spec.domain);
  out += segment_comment(n, two ? "y = (x1, omega)" : "y = x - equilibrium (wrapped)");
  out += pr.function_head(pr.bool_type(), n + "_is_inside_sampled", params(spec, pr)) + " {\n";
  out += fmt::format(two ? "  {0} p1[{2}], p2[{2}], v[{2}], y[2], r;\n{3}  int i, k;\n"
                         : "  {0} y[{1}], pw[{1}][{2}], v[{2}], r;\n{3}  int i, k, zero = 1;\n",
                     pr.real(), dim, m + 1, segment_locals(pr, m));
  out += fmt::format("  if (!{}_in_range({})) return 0;\n", n, args(spec)) + shift_statements(spec);
  out += fmt::format(
      "  r = 0;\n"
      "  for (i = 0; i < {1}; ++i)\n"
      "    for (k = 0; k < {1}; ++k) r += {0}_domain[i*{1} + k]*y[i]*y[k];\n"
      "  if (!(r <= 1)) return 0;\n",
      n, dim);
  out += fmt::format(two ? "  if (y[0] == 0 && y[1] == 0) return 1;\n"
                           "  p1[1] = y[0];\n"
                           "  p2[1] = y[1];\n"
                           "  for (k = 2; k <= {1}; ++k) {{\n"
                           "    p1[k] = p1[k - 1]*p1[1];\n"
                           "    p2[k] = p2[k - 1]*p2[1];\n"
                           "  }}\n"
                         : "  for (i = 0; i < {0}; ++i) zero = zero && y[i] == 0;\n"
                           "  if (zero) return 1;\n"
                           "  for (i = 0; i < {0}; ++i) {{\n"
                           "    pw[i][0] = 1;\n"
                           "    for (k = 1; k <= {1}; ++k) pw[i][k] = pw[i][k - 1]*y[i];\n"
                           "  }}\n",
                     dim, m);
  out += fmt::format("  for (k = 0; k <= {}; ++k) v[k] = 0;\n", m);
  Monomials terms = spec.V.terms();
  if (two)
    std::sort(terms.begin(), terms.end(),
              [](const auto& a, const auto& b) { return a.alpha < b.alpha; });
  for (const auto& t : terms) {
    // c·y^α as the library rounds it, (c·y_1^α_1)·y_2^α_2..., with its exact factors 1 left out.
    std::string term = pr.literal(t.value);
    for (size_t i = 0; i < t.alpha.size(); ++i)
      if (t.alpha[i] > 0)
        term += two ? fmt::format("*p{}[{}]", i + 1, t.alpha[i])
                    : fmt::format("*pw[{}][{}]", i, t.alpha[i]);
    out += fmt::format("  v[{}] += {};\n", total_degree(t.alpha), term);
  }
  return out + segment_statements(n, m);
}

// NAME_is_inside_certified: the cell of B (a bit of NAME_certified_cells), then V ≤ c.
std::string certified_region(const EvaluatorSpec& spec, const CFamilyPrinter& pr) {
  const std::string& n = spec.name;
  const int dim = spec.V.dimension();
  const bool two = dim == 2;
  std::vector<std::string> min_names;
  for (int d = 1; d <= dim; ++d)
    min_names.push_back(two && d == 2 ? n + "_certified_omega_min"
                                      : fmt::format("{}_certified_x{}_min", n, d));
  std::string out = certified_constants(*spec.certified, static_cast<size_t>(dim), n, min_names,
                                        two ? "(x1, omega)" : "y", pr);
  out += "\n/* Inside the certified region: every state here settles on the SEP (a proof). */\n";
  out += pr.function_head(pr.bool_type(), n + "_is_inside_certified", params(spec, pr)) + " {\n";
  if (two)
    out += fmt::format(
        "  {0} u, w;\n"
        "  int k;\n"
        "  if (!{1}_in_range(delta, omega)) return 0;\n"
        "  u = ({1}_x1(delta) - {1}_certified_x1_min) / {1}_certified_h1;\n"
        "  w = (omega - {1}_certified_omega_min) / {1}_certified_h2;\n"
        "  if (!(u >= 0 && u < {1}_certified_n1 && w >= 0 && w < {1}_certified_n2)) return 0;\n"
        "  k = (int)u * {1}_certified_n2 + (int)w;\n",
        pr.real(), n);
  else
    out += fmt::format("  {} y[{}], u;\n  int k = 0;\n  if (!{}_in_range(x)) return 0;\n",
                       pr.real(), dim, n) +
           shift_statements(spec);
  for (int d = 1; !two && d <= dim; ++d)
    out += fmt::format(
        "  u = (y[{0}] - {1}_certified_x{2}_min) / {1}_certified_h{2};\n"
        "  if (!(u >= 0 && u < {1}_certified_n{2})) return 0;\n"
        "  k = k * {1}_certified_n{2} + (int)u;\n",
        d - 1, n, d);
  return out + fmt::format(
                   "  if (!(({0}_certified_cells[k / 8] >> (k % 8)) & 1)) return 0;\n"
                   "  return {0}_{1} <= {0}_certified_level;\n}}\n",
                   n, two ? "value(delta, omega)" : "polynomial(y)");
}

// evaluator_region(spec), for a state x of a number per state (throws Error otherwise).
LyapunovRegion region_of_state(const EvaluatorSpec& spec, const Eigen::VectorXd& x) {
  LyapunovRegion region = evaluator_region(spec);
  if (x.size() != spec.V.dimension())
    throw Error(
        fmt::format("codegen: a state of {} numbers for {} states", x.size(), spec.V.dimension()));
  return region;
}

// y = shifted_state(x) in a cell of B and V(x) ≤ the certified level.
bool in_certified_region(const CertifiedRegionSpec& r, const LyapunovRegion& region,
                         const Eigen::VectorXd& x) {
  const Eigen::VectorXd y = shifted_state(x, region.equilibrium, region.periods);
  return in_certified_cell(r, y.data(), static_cast<size_t>(y.size())) &&
         region.value(x) <= r.level;
}

}  // namespace

void add_parameters(EvaluatorSpec& spec, const Params& params) {
  for (const auto& info : param_table())
    spec.parameters.emplace_back(info.key, fmt::format("{} {}", params.*(info.member), info.unit));
}

bool is_c_identifier(const std::string& name) {
  // The keywords of C11 and C++20 (and C23's typeof).
  static const std::set<std::string> keywords = [] {
    std::istringstream in(
        "auto break case char const continue default do double else enum extern float for goto if "
        "inline int long register restrict return short signed sizeof static struct switch "
        "typedef union unsigned void volatile while _Bool _Complex _Imaginary alignas alignof and "
        "and_eq asm bitand bitor bool catch char16_t char32_t class compl constexpr const_cast "
        "decltype delete dynamic_cast explicit export false friend mutable namespace new noexcept "
        "not not_eq nullptr operator or or_eq private protected public reinterpret_cast "
        "static_assert static_cast template this thread_local throw true try typeid typename "
        "using virtual wchar_t xor xor_eq char8_t concept consteval constinit co_await co_return "
        "co_yield requires typeof typeof_unqual");
    std::set<std::string> words;
    for (std::string word; in >> word;) words.insert(word);
    return words;
  }();
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  for (char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') ||
        static_cast<unsigned char>(ch) > 127)
      return false;
  return keywords.count(name) == 0;
}

void validate_evaluator_name(const std::string& name) {
  const auto refuse = [&](const char* why) {
    throw Error(fmt::format("codegen: name must be a C/C++ identifier prefix, got '{}': {}",
                            message_text(name), why));  // one line, however the name is made
  };
  if (name.empty()) refuse("it is empty");
  if (!is_c_identifier(name)) {
    const bool word = std::all_of(name.begin(), name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    });
    refuse(word && !std::isdigit(static_cast<unsigned char>(name[0]))
               ? "it is a C/C++ keyword"
               : "use letters, digits and '_' (ASCII), not starting with a digit");
  }
  if (name[0] == '_') refuse("a leading underscore is reserved to the implementation");
  if (name.find("__") != std::string::npos) refuse("a double underscore is reserved");
  if (name.back() == '_') refuse("a trailing underscore makes NAME__value (reserved)");
}

EvaluatorSpec gfl_evaluator_spec(const Polynomial& V, double level, double sep_delta) {
  EvaluatorSpec spec;
  spec.V = V;
  spec.level = level;
  spec.equilibrium = Eigen::Vector2d(sep_delta, 0.0);
  spec.states = {{"delta", "rad", 2 * kPi}, {"omega", "rad/s", std::nullopt}};
  spec.domain = box_domain(kLevelDeltaMax, kLevelOmegaMax);
  return spec;
}

void EvaluatorSpec::validate() const {
  validate_evaluator_name(name);
  check_states(*this);
  if (V.degree() < 1) throw Error("codegen: the polynomial V has degree 0");
  require_finite(level, "the critical level");
  const int n = V.dimension();
  if (n != 2 && !model)
    throw Error(fmt::format(
        "codegen: model (its name and description) must be given for a V of {} states", n));
  if (n != 2) return;
  const std::string of = model ? "model " + model->name : std::string("the GFL converter's PLL");
  if (equilibrium[1] != 0.0 || states[1].period)
    throw Error(fmt::format(
        "codegen: the 2-argument header takes x2 = omega as is: state {} of {} must be 0 at the "
        "equilibrium (it is {}) and not periodic",
        states[1].name, of, equilibrium[1]));
  if (states[0].period && std::abs(*states[0].period - 2 * kPi) > 1e-12)
    throw Error(fmt::format(
        "codegen: the 2-argument header wraps delta with period 2 pi; state {} of {} has period {}",
        states[0].name, of, *states[0].period));
}

EvaluatorRange evaluator_range(const EvaluatorSpec& spec, CodegenPrecision precision) {
  check_states(spec);
  const bool is_double = precision == CodegenPrecision::kDouble;
  const int top = is_double ? 26 : 12;  // the wrap's range: 2^26 rad / 2^12 rad
  const std::vector<Polynomial::Term> terms = spec.V.terms();
  const size_t n = spec.states.size();
  // The largest e in 2..top at which the exponents at(e) fit (1 if none).
  const auto largest = [&](const auto& at) {
    int e = top;
    while (e >= 2 && !fits(terms, at(e), is_double)) --e;
    return e;
  };
  EvaluatorRange r;
  bool periodic = false;
  if (n == 2) {  // delta's exponent first (wrapped: top, and |x1| ≤ π < 2^2), then omega's
    periodic = spec.states[0].period.has_value();
    const int delta = periodic ? top : largest([](int e) { return std::vector<int>{e, e}; });
    const int x1 = periodic ? 2 : delta;
    r.exponents = {delta, largest([x1](int e) { return std::vector<int>{x1, e}; })};
  } else {
    for (const auto& s : spec.states) periodic = periodic || s.period.has_value();
    r.exponents.assign(n, largest([n](int e) { return std::vector<int>(n, e); }));
  }
  if (*std::min_element(r.exponents.begin(), r.exponents.end()) < 2)
    throw Error(fmt::format("codegen: V overflows {} already for |x| < 4 (coefficients too large)",
                            is_double ? "double" : "float"));
  for (int e : r.exponents) r.bounds.push_back(std::ldexp(1.0, e));
  if (periodic) r.wrap_error = 4 * (is_double ? 0x1p-53 : 0x1p-24) * r.bounds[0];
  return r;
}

std::string generate_evaluator(const EvaluatorSpec& spec, const CodegenOptions& options) {
  spec.validate();
  const CFamilyPrinter pr(options.language, options.precision);
  const std::string& n = spec.name;
  const EvaluatorRange range = evaluator_range(spec, options.precision);
  const std::string guard = include_guard(n, options);
  std::string out = banner(spec, options, pr, range);
  out += fmt::format("#ifndef {0}\n#define {0}\n\n", guard);
  out += pr.preamble() + "\n" + pr.open_scope();
  out += pr.real_constant(n + "_critical_level", spec.level);
  out += functions(spec, options, pr, range);
  // The decision: with a certified region its test is NAME_is_inside (one V and a cell test,
  // backed by a proof); without one only the sampled segment test, named NAME_is_inside_sampled
  // so that no controller takes it for a proved decision (SPEC §7).
  if (!spec.certified) {
    require_segment_test(spec.V);
    out += sampled_region(spec, pr);
  } else {
    out += certified_region(spec, pr);
    out += fmt::format(
        "\n/* The default decision when the region is certified: {0}_is_inside_certified. */\n", n);
    out += pr.function_head(pr.bool_type(), n + "_is_inside", params(spec, pr)) +
           fmt::format(" {{\n  return {}_is_inside_certified({});\n}}\n", n, args(spec));
  }
  out += pr.close_scope();
  out += fmt::format("\n#endif /* {} */\n", guard);
  return out;
}

void write_evaluator(const std::string& path, const EvaluatorSpec& spec,
                     const CodegenOptions& options) {
  write_file_atomically(path, generate_evaluator(spec, options), "codegen");
}

LyapunovRegion evaluator_region(const EvaluatorSpec& spec) {
  spec.validate();
  std::vector<std::optional<double>> periods;
  for (const auto& s : spec.states) periods.push_back(s.period);
  if (spec.V.dimension() == 2 && periods[0]) periods[0] = 2 * kPi;  // the 2-argument NAME_x1
  return {spec.V, spec.level, spec.equilibrium, periods, spec.domain};
}

bool evaluator_is_inside(const EvaluatorSpec& spec, CodegenPrecision precision,
                         const Eigen::VectorXd& x) {
  const LyapunovRegion region = region_of_state(spec, x);
  const EvaluatorRange range = evaluator_range(spec, precision);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!(std::isfinite(x[i]) &&
          std::abs(x[i] - spec.equilibrium[i]) < range.bounds[static_cast<size_t>(i)]))
      return false;
  return spec.certified ? in_certified_region(*spec.certified, region, x) : region.contains(x);
}

bool evaluator_is_inside_certified(const EvaluatorSpec& spec, const Eigen::VectorXd& x) {
  const LyapunovRegion region = region_of_state(spec, x);
  return spec.certified && in_certified_region(*spec.certified, region, x);
}

}  // namespace lyapkit
