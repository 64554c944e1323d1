// The n-state prover of certify() (solvers/certify/certify.h) for a model file's post-fault stage:
// its compiled tapes evaluated in balls, n ≤ kMaxCertifyStates.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>

#include "lib/error.h"
#include "lib/parallel_internal.h"
#include "lib/stopwatch.h"
#include "solvers/certify/ball_tape_internal.h"
#include "solvers/certify/certify_kernel_internal.h"
#include "solvers/level/critical_level.h"

namespace lyapkit {

using internal::Ball;
using internal::BallPolynomial;
using internal::Box;

namespace {

constexpr int kRays[4] = {0, 0, 720, 2000};        // rays of the extent of {V ≤ c}, by n
constexpr int kGridCells[4] = {0, 0, 64, 64};      // cells of B's grid per axis, by n
constexpr int kExcludeDepth[4] = {0, 0, 8, 12};    // halvings of a cell to prove V > c on it, by n
constexpr double kRayStep = 0.01, kRayReach = 30;  // ray march, in units of sqrt(c) of V₂

std::vector<double> ball_means(const std::vector<Ball>& m) {
  std::vector<double> out;
  for (const Ball& b : m) out.push_back(0.5 * (b.lower() + b.upper()));
  return out;
}

// F(SEP + x) − F(SEP) and its Jacobian, in balls.
class FieldN {
 public:
  FieldN(const TapeForm& post, const Eigen::VectorXd& sep)
      : rhs_(post.rhs_tape()), jacobian_(post.jacobian_tape()), n_(static_cast<int>(sep.size())) {
    for (int d = 0; d < n_; ++d) sep_.emplace_back(sep[d]);
    f0_.resize(static_cast<size_t>(n_));
    internal::evaluate(rhs_, sep_.data(), f0_.data());
  }
  int dimension() const { return n_; }
  void f(const Ball* x, Ball* out) const {
    const std::vector<Ball> at = absolute(x);
    internal::evaluate(rhs_, at.data(), out);
    for (int d = 0; d < n_; ++d) out[d] = out[d] - f0_[static_cast<size_t>(d)];
  }
  // out[i·n + j] = ∂f_i/∂x_j.
  void jacobian(const Ball* x, Ball* out) const {
    const std::vector<Ball> at = absolute(x);
    internal::evaluate(jacobian_, at.data(), out);
  }
  void second(const ExpressionTape& tape, const Ball* x, Ball* out) const {
    const std::vector<Ball> at = absolute(x);
    internal::evaluate(tape, at.data(), out);
  }
  // ∂f_i/∂x_j at the SEP, row-major: the midpoints of its balls.
  std::vector<double> linear() const {
    std::vector<Ball> zero(static_cast<size_t>(n_), Ball(0.0)), J(static_cast<size_t>(n_ * n_));
    jacobian(zero.data(), J.data());
    return ball_means(J);
  }
  double defect() const {
    double m = 0;
    for (const Ball& b : f0_) m = std::max(m, b.mag_upper());
    return m;
  }

 private:
  std::vector<Ball> absolute(const Ball* x) const {
    std::vector<Ball> at;
    at.reserve(static_cast<size_t>(n_));
    for (int d = 0; d < n_; ++d) at.push_back(sep_[static_cast<size_t>(d)] + x[d]);
    return at;
  }
  const ExpressionTape &rhs_, &jacobian_;
  int n_;
  std::vector<Ball> sep_, f0_;
};

// Whether the symmetric n×n ball matrix s (row-major) is positive definite: every pivot of its
// elimination, a ratio of leading principal minors, is > 0 (Sylvester's criterion).
bool positive_definite(std::vector<Ball> s, int n) {
  for (int k = 0; k < n; ++k) {
    const Ball pivot = s[static_cast<size_t>(k * n + k)];
    if (!(pivot.lower() > 0)) return false;
    for (int i = k + 1; i < n; ++i) {
      const Ball l = s[static_cast<size_t>(i * n + k)] / pivot;
      for (int j = k + 1; j < n; ++j)
        s[static_cast<size_t>(i * n + j)] =
            s[static_cast<size_t>(i * n + j)] - l * s[static_cast<size_t>(k * n + j)];
    }
  }
  return true;
}

// A proved bound t of an eigenvalue of the symmetric ball matrix m: the largest of
// guess·factors with sign·(m − t I) positive definite (sign 1: t ≤ λmin, −1: t ≥ λmax); NaN if
// none.
double eigenvalue_bound(const std::vector<Ball>& m, int n, double guess, int sign) {
  for (double factor : {0.999, 0.99, 0.9, 0.5}) {
    const double t = sign > 0 ? guess * factor : guess / factor;
    std::vector<Ball> s(m.size());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Ball e = m[static_cast<size_t>(i * n + j)] - (i == j ? Ball(t) : Ball(0.0));
        s[static_cast<size_t>(i * n + j)] = sign > 0 ? e : -e;
      }
    if (positive_definite(s, n)) return t;
  }
  return std::nan("");
}

// (c) in scaled coordinates z = D⁻¹x (D_d = 1/sqrt(Q_dd), Q V's quadratic part, so that every z_d
// is of the region's size): W = zᵀPz with A_zᵀP + PA_z = −I, A_z = D⁻¹AD (P in doubles, every
// bound proved in balls). On |z_d| ≤ r0, |f_z(z) − A_z z| ≤ K|z|² with K = ½ (Σ_ijk sup
// |∂_j∂_k f_z,i|²)^½, f_z(z) = D⁻¹f(Dz); so Ẇ ≤ −s_min|z|² + 2 p_max K |z|³.
LocalCertificate local_certificate(const FieldN& field, const ExpressionTape& second,
                                   const std::vector<double>& scale) {
  const int n = field.dimension();
  const size_t nn = static_cast<size_t>(n * n);
  auto at = [n](int i, int j) { return static_cast<size_t>(i * n + j); };
  std::vector<Ball> D;
  for (double d : scale) D.emplace_back(d);
  std::vector<Ball> zero(static_cast<size_t>(n), Ball(0.0)), a(nn);
  field.jacobian(zero.data(), a.data());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a[at(i, j)] = a[at(i, j)] * D[j] / D[i];
  const std::vector<double> a_mid = ball_means(a);
  const Eigen::MatrixXd A =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          a_mid.data(), n, n);
  if (!A.allFinite())
    throw Error("certify: the Jacobian at the SEP is not finite; no local certificate");
  Eigen::MatrixXd P = lyapunov_matrix(A, Eigen::MatrixXd::Identity(n, n), "certify");
  P = 0.5 * (P + P.transpose()).eval();
  std::vector<Ball> pb(nn), s(nn);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) pb[at(i, j)] = Ball(P(i, j));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      Ball e(0.0);  // (AᵀP + PA)_ij = Σ_k A_ki P_kj + P_ik A_kj
      for (int k = 0; k < n; ++k) e = e + a[at(k, i)] * pb[at(k, j)] + pb[at(i, k)] * a[at(k, j)];
      s[at(i, j)] = -e;
    }
  const std::vector<double> s_mid = ball_means(s);
  const Eigen::MatrixXd S =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          s_mid.data(), n, n);
  const Eigen::VectorXd s_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues();
  const Eigen::VectorXd p_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
  const double s_min = eigenvalue_bound(s, n, s_eig[0], 1);
  const double p_min = eigenvalue_bound(pb, n, p_eig[0], 1);
  const double p_max = eigenvalue_bound(pb, n, p_eig[n - 1], -1);
  if (!(s_min > 0 && p_min > 0 && p_max > 0))
    throw Error("certify: the quadratic local certificate is not positive definite (a bug?)");
  // ρ = min(r0, s_min/(2 p_max K(r0))), r0 shrunk to ρ while that helps.
  double r0 = 1.0;
  Ball rho;
  for (int it = 0; it < 8; ++it) {
    std::vector<Ball> box, h(nn * static_cast<size_t>(n));
    for (int d = 0; d < n; ++d) box.push_back(Ball(0.0, r0) * D[d]);
    field.second(second, box.data(), h.data());
    Ball sum(0.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Ball e =
              h[at(i, j) * static_cast<size_t>(n) + static_cast<size_t>(k)] * D[j] * D[k] / D[i];
          const Ball m(e.mag_upper());
          sum = sum + m * m;
        }
    const Ball K = internal::sqrt(sum) * Ball(0.5);
    rho = Ball(s_min) / (Ball(2.0) * Ball(p_max) * K);
    if (!(rho.upper() < r0)) {
      rho = Ball(r0);
      break;
    }
    r0 = rho.lower();
  }
  const Ball half = rho * Ball(0.5);
  const double w0 = (Ball(p_min) * half * half).lower();
  // N = ∏[−m D_d, m D_d]: |z|² ≤ n m² ≤ w0/p_max, so W ≤ w0 on N.
  const double m = 0.999 * internal::sqrt(Ball(w0) / (Ball(n) * Ball(p_max))).lower();
  if (!(w0 > 0 && m > 0 && (Ball(n) * Ball(m) * Ball(m) * Ball(p_max)).upper() <= w0))
    throw Error(
        "certify: the local certificate's neighbourhood is empty (the second derivatives of the "
        "dynamics are not finite near the SEP)");
  LocalCertificate local;
  const Eigen::VectorXd inverse = Eigen::Map<const Eigen::VectorXd>(scale.data(), n).cwiseInverse();
  local.P = inverse.asDiagonal() * P * inverse.asDiagonal();  // W in x, rounded (reported)
  local.w0 = w0;
  for (int d = 0; d < n; ++d) local.n.push_back((Ball(m) * D[d]).lower());
  local.rho = rho.lower();
  return local;
}

// D_d = 1/sqrt(Q_dd), Q the quadratic part of V.
std::vector<double> state_scale(const Polynomial& V) {
  const Eigen::MatrixXd Q = quadratic_form(V.dimension(), V.part(2));
  std::vector<double> D;
  for (int d = 0; d < V.dimension(); ++d) D.push_back(1.0 / std::sqrt(Q(d, d)));
  return D;
}

// What one cell of B's branch-and-bound found; merged in the cells' order.
struct Outcome {
  long boxes = 0, proved = 0, discarded = 0, local = 0, failing_count = 0;
  int depth = 0;
  std::vector<CertifyBox> failing;
  std::vector<CertifyLeaf> leaves;
  std::optional<CertifyCounterexample> counterexample;  // the first one in the cell
  bool out_of_boxes = false;
  double min_discard = HUGE_VAL;  // the least lower bound of V on the discarded boxes
};

// What is known of one cell of the fixed grid from earlier levels of a search
// (certify_memo_internal.h), with the resolved tree's counts or the failure.
struct CellMemo : internal::CellFacts {
  Outcome outcome;
};

// The n-state prover on the stage's tapes.
class TapeProver : public internal::CellProver<CellMemo> {
 public:
  TapeProver(const TapeForm& post, const Eigen::VectorXd& sep, const Polynomial& V,
             const CertifyOptions& options)
      : CellProver(V.dimension(), kGridCells[V.dimension()], "{V <= c} on rays", {}, {}, options),
        V_(V),
        balls_(V),
        field_(post, sep),
        A_(field_.linear()),
        flow_(balls_.along_linear(A_.data())) {
    local_ = local_certificate(field_, post.second_derivative_tape(), state_scale(V));
  }

  // The certified region {x ∈ B : V ≤ c_certified} (certified_ecct_region).
  EcctRegion ecct_region(const FaultScenario& scenario, const Polynomial& V,
                         const CertifyResult& r) const override {
    return certified_ecct_region(scenario, V, r);
  }
  double pm_defect() const override { return field_.defect(); }

 private:
  void start_grid(const CellGrid& g) override {
    if (!o_.record_leaves) memo_.assign(cell_count(g), CellMemo{});
  }
  void fix_grid(const CellGrid&) override {}

  // The extent of the star-shaped part of {V ≤ c}: first crossings of c on rays x = r·L⁻ᵀu
  // (V₂ = xᵀQx, Q = LLᵀ). False (a failing "boundary" point) when a ray stays below c.
  bool extent(double c, CertifyProof& proof, std::vector<double>& lo,
              std::vector<double>& hi) override {
    const Eigen::MatrixXd Q = quadratic_form(n_, V_.part(2));
    const Eigen::LLT<Eigen::MatrixXd> llt(Q);
    const Eigen::MatrixXd T = llt.matrixU().solve(Eigen::MatrixXd::Identity(n_, n_));  // L⁻ᵀ
    const double step = kRayStep * std::sqrt(c);
    for (const Eigen::VectorXd& u : sphere_directions(n_, kRays[n_], 0.0)) {
      const Eigen::VectorXd w = T * u;
      const RayPolynomial ray = V_.along(w);
      double a = 0, b = step;
      while (b <= kRayReach * std::sqrt(c) && ray.value(b) <= c) a = b, b += step;
      if (!(ray.value(b) > c)) {
        Box end;
        for (int d = 0; d < n_; ++d) end.mid[static_cast<size_t>(d)] = b * w[d];
        record(proof.failing, proof.failing_count, end, Shifted(balls_, end).value(end), "boundary",
               "V < c up to the search reach on its ray");
        proof.message = fmt::format(
            "not decided: V < {} up to {} sqrt(c) along a ray (direction {}): no bounded region", c,
            kRayReach, fmt::join(u.data(), u.data() + n_, ", "));
        return false;
      }
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (a + b);
        (ray.value(mid) <= c ? a : b) = mid;
      }
      for (int d = 0; d < n_; ++d) {
        lo[static_cast<size_t>(d)] = std::min(lo[static_cast<size_t>(d)], b * w[d]);
        hi[static_cast<size_t>(d)] = std::max(hi[static_cast<size_t>(d)], b * w[d]);
      }
    }
    return true;
  }

  // V in h = x − (centre of a grid cell).
  struct Shifted {
    BallPolynomial p;
    std::array<Ball, kMaxCertifyStates> centre;
    int n;
    Shifted(const BallPolynomial& V, const Box& cell)
        : p(V.shifted(cell.mid.data())), n(V.dimension()) {
      for (int d = 0; d < n; ++d)
        centre[static_cast<size_t>(d)] = Ball(cell.mid[static_cast<size_t>(d)]);
    }
    // h at y's centre (a point up to rounding) and over y.
    void offsets(const Box& y, Ball* h, Ball* H) const {
      for (int d = 0; d < n; ++d) {
        h[d] = Ball(y.mid[static_cast<size_t>(d)]) - centre[static_cast<size_t>(d)];
        H[d] = h[d] + Ball(0.0, y.rad[static_cast<size_t>(d)]);
      }
    }
    // The centred form V(h) + Σ ∂_d V(H)·[±r_d].
    Ball value(const Box& y) const {
      std::array<Ball, kMaxCertifyStates> h, H;
      offsets(y, h.data(), H.data());
      Ball v = p.value(h.data());
      for (int d = 0; d < n; ++d)
        v = v + p.derivative(d, H.data()) * Ball(0.0, y.rad[static_cast<size_t>(d)]);
      return v;
    }
  };

  // (a) halved down to kExcludeDepth.
  bool above(const CellGrid& g, size_t id, double c, CertifyProof& proof, double& least) override {
    const Box x = cell(g, id);
    // A corner or the centre with V ≤ c (in doubles: joining B is always safe) settles it
    // before any ball arithmetic.
    for (int corner = 0; corner <= 1 << n_; ++corner) {
      Eigen::VectorXd point(n_);
      for (int d = 0; d < n_; ++d)
        point[d] =
            x.mid[static_cast<size_t>(d)] +
            (corner == 1 << n_ ? 0.0 : (corner >> d & 1 ? 1 : -1)) * x.rad[static_cast<size_t>(d)];
      if (V_.value(point) <= c) return false;
    }
    const Shifted v(balls_, x);
    std::vector<Box> stack = {x}, pieces;
    while (!stack.empty()) {
      const Box y = stack.back();
      stack.pop_back();
      ++proof.boxes;
      const double lower = v.value(y).lower();
      if (lower > c) {
        least = std::min(least, lower);
        pieces.push_back(y);
        continue;
      }
      Eigen::VectorXd mid(n_);
      for (int d = 0; d < n_; ++d) mid[d] = y.mid[static_cast<size_t>(d)];
      if (y.depth >= kExcludeDepth[n_] || V_.value(mid) <= c) return false;
      const std::array<Box, 2> h = halves(y, x);
      stack.insert(stack.end(), h.begin(), h.end());
    }
    for (const Box& y : pieces) leaf(proof.leaves, CertifyLeaf::kBoundary, y);
    return true;
  }

  // (a), layer by layer: a layer's new neighbours are proved on up to options.threads threads,
  // each on its own, and merged in order (B, counts and leaves do not depend on the threads).
  bool flood(CellGrid& g, double c, CertifyProof& proof) override {
    const size_t start = origin_cell(g);
    g.in.assign(cell_count(g), 0);
    excluded_.clear();
    std::vector<char> seen(g.in.size(), 0);
    std::vector<size_t> layer = {start};
    seen[start] = g.in[start] = 1;
    while (!layer.empty()) {
      std::vector<size_t> candidates;
      for (size_t id : layer)
        for (const long next : neighbours(g, id)) {
          if (next < 0) {
            const Box x = cell(g, id);
            record(proof.failing, proof.failing_count, x, Shifted(balls_, x).value(x), "boundary",
                   "B's flood reaches the grid's border here");
            return false;
          }
          if (seen[static_cast<size_t>(next)]) continue;
          seen[static_cast<size_t>(next)] = 1;
          candidates.push_back(static_cast<size_t>(next));
        }
      std::vector<CertifyProof> parts(candidates.size());
      std::vector<char> above_c(candidates.size(), 0);
      internal::parallel_for(static_cast<int>(candidates.size()), o_.threads_or_default(),
                             [&](int i) {
                               const size_t k = static_cast<size_t>(i);
                               if (!stop_.stopping())
                                 above_c[k] = excluded(g, candidates[k], c, parts[k]);
                             });
      stop_.check();
      layer.clear();
      for (size_t k = 0; k < candidates.size(); ++k) {
        proof.boxes += parts[k].boxes;
        proof.leaves.insert(proof.leaves.end(), parts[k].leaves.begin(), parts[k].leaves.end());
        if (above_c[k]) {
          excluded_.push_back(candidates[k]);
        } else {
          g.in[candidates[k]] = 1;
          layer.push_back(candidates[k]);
        }
      }
    }
    return true;
  }

  // (b) on every cell of B, on up to options.threads threads; the outcomes are merged in the
  // cells' order (with stop_at_first_failure, up to the first failing cell), so counts and box
  // lists do not depend on the threads.
  void prove_cells(double c, CertifyProof& proof, bool stop_at_first_failure) override {
    std::vector<size_t> cells;
    for (size_t id = 0; id < proof.cells.in.size(); ++id)
      if (proof.cells.in[id]) cells.push_back(id);
    std::vector<Outcome> outcomes(cells.size());
    // 1: the memo resolves cell k at c, 2: it fails there, 0: not known.
    std::vector<char> known(cells.size(), 0);
    if (!memo_.empty())
      for (size_t k = 0; k < cells.size(); ++k) {
        bool failed = false;
        if (memo_[cells[k]].decides_tree(c, &failed)) known[k] = failed ? 2 : 1;
      }
    std::atomic<size_t> first_failure{cells.size()};
    if (stop_at_first_failure)
      first_failure = static_cast<size_t>(std::find(known.begin(), known.end(), 2) - known.begin());
    // Boxes of the flood and of the cells done: once over max_boxes the merge stops before any
    // cell taken later, so those are skipped.
    std::atomic<long> boxes{proof.boxes};
    internal::parallel_for(static_cast<int>(cells.size()), o_.threads_or_default(), [&](int i) {
      const size_t k = static_cast<size_t>(i);
      if ((stop_at_first_failure && k > first_failure.load()) || boxes.load() >= o_.max_boxes ||
          known[k] != 0 || stop_.stopping())
        return;
      outcomes[k] = branch_and_bound(cell(proof.cells, cells[k]), c, stop_at_first_failure);
      boxes += outcomes[k].boxes;
      if (outcomes[k].failing_count > 0 || outcomes[k].out_of_boxes) {
        size_t seen = first_failure.load();
        while (k < seen && !first_failure.compare_exchange_weak(seen, k)) {
        }
      }
    });
    stop_.check();  // before any cell stopped halfway is merged or memoised
    for (size_t k = 0; k < cells.size(); ++k) {
      if (known[k] != 0) outcomes[k] = memo_[cells[k]].outcome;
      const Outcome& o = outcomes[k];
      if (!memo_.empty() && known[k] == 0 && !o.out_of_boxes &&
          proof.boxes + o.boxes < o_.max_boxes) {
        CellMemo& m = memo_[cells[k]];
        m.record_tree(c, o.failing_count > 0, o.min_discard);
        m.outcome = o;
      }
      proof.boxes += o.boxes;
      proof.proved += o.proved;
      proof.discarded += o.discarded;
      proof.local += o.local;
      proof.depth = std::max(proof.depth, o.depth);
      proof.failing_count += o.failing_count;
      for (const CertifyBox& b : o.failing)
        if (static_cast<int>(proof.failing.size()) < o_.max_failing) proof.failing.push_back(b);
      if (!proof.counterexample) proof.counterexample = o.counterexample;
      proof.leaves.insert(proof.leaves.end(), o.leaves.begin(), o.leaves.end());
      if (o.out_of_boxes || proof.boxes >= o_.max_boxes) {
        proof.message = internal::budget_message(o_.max_boxes);
        return;
      }
      if (stop_at_first_failure && o.failing_count > 0) return;
    }
  }

  // (b) on one cell b: every box with V ≤ c somewhere is proved (V̇ < 0), inside N, or split;
  // cut short, its outcome moot, once stop_ is stopping.
  Outcome branch_and_bound(const Box& b, double c, bool stop_at_first_failure) const {
    Outcome out;
    const Shifted v(balls_, b), w(flow_, b);
    const size_t n = static_cast<size_t>(n_);
    std::array<Ball, kMaxCertifyStates> h, H, X, m, g, gm, fm, fx, d, gmid, gx, dq;
    std::vector<Ball> J(n * n), Jg(n * n);
    std::vector<Box> stack = {b};
    while (!stack.empty() && !stop_.stopping()) {
      if (out.boxes >= o_.max_boxes) {
        out.out_of_boxes = true;
        return out;
      }
      const Box x = stack.back();
      stack.pop_back();
      ++out.boxes;
      out.depth = std::max(out.depth, x.depth);
      if (inside_local(x)) {
        ++out.local;
        leaf(out.leaves, CertifyLeaf::kLocal, x);
        continue;
      }
      v.offsets(x, h.data(), H.data());
      Ball v_box = v.p.value(h.data());
      for (size_t e = 0; e < n; ++e) {
        g[e] = v.p.derivative(static_cast<int>(e), H.data());
        v_box = v_box + g[e] * Ball(0.0, x.rad[e]);
      }
      if (v_box.lower() > c) {
        out.min_discard = std::min(out.min_discard, v_box.lower());
        ++out.discarded;
        leaf(out.leaves, CertifyLeaf::kDiscarded, x);
        continue;
      }
      // Two enclosures of V̇ on the box, intersected. (i) The centred form of V̇ = ∇V·f:
      // V̇(m) + Σ_j ∂_jV̇(X)·[±r_j], ∂_jV̇ = Σ_i ∂_j∂_iV f_i + ∂_iV ∂_jf_i. (ii) V̇ = p + q with
      // p = ∇V·(A x) (A = ∂f(0), exact doubles), a polynomial whose exact coefficients keep the
      // cancellations of a stiff A (its quadratic part is −φ), by its centred form; and
      // q = ∇V·g, g(x) = f(x) − A x = O(|x|²), by the mean-value form with
      // g(X) ⊂ g(m) + (J(X) − A)·[±r]. Near the SEP (ii) is far tighter: what (i) loses to the
      // products of ∂²V with a stiff f is then O(|x|)·r, not O(|x|³)·r/|x|.
      for (size_t e = 0; e < n; ++e) {
        m[e] = Ball(x.mid[e]);
        X[e] = Ball(x.mid[e], x.rad[e]);
        gm[e] = v.p.derivative(static_cast<int>(e), h.data());
      }
      field_.f(m.data(), fm.data());
      field_.f(X.data(), fx.data());
      field_.jacobian(X.data(), J.data());
      Ball vdot_mid(0.0), q(0.0);
      for (size_t i = 0; i < n; ++i) {
        vdot_mid = vdot_mid + gm[i] * fm[i];
        gmid[i] = fm[i];
        for (size_t j = 0; j < n; ++j) gmid[i] = gmid[i] - Ball(A_[i * n + j]) * m[j];
        gx[i] = gmid[i];
        for (size_t j = 0; j < n; ++j) {
          Jg[i * n + j] = J[i * n + j] - Ball(A_[i * n + j]);
          gx[i] = gx[i] + Jg[i * n + j] * Ball(0.0, x.rad[j]);
        }
        q = q + gm[i] * gmid[i];
      }
      Ball vdot = vdot_mid, split_form = w.value(x) + q;
      for (size_t j = 0; j < n; ++j) {
        d[j] = Ball(0.0);
        dq[j] = Ball(0.0);
        for (size_t i = 0; i < n; ++i) {
          const Ball second = v.p.second(static_cast<int>(j), static_cast<int>(i), H.data());
          d[j] = d[j] + second * fx[i] + g[i] * J[i * n + j];
          dq[j] = dq[j] + second * gx[i] + g[i] * Jg[i * n + j];
        }
        vdot = vdot + d[j] * Ball(0.0, x.rad[j]);
        split_form = split_form + dq[j] * Ball(0.0, x.rad[j]);
      }
      if (!arb_intersection(vdot.get(), vdot.get(), split_form.get(), internal::kBallPrecision))
        LYAPKIT_ASSERT(false);  // two enclosures of the same range cannot be disjoint
      if (vdot.upper() < 0) {
        ++out.proved;
        leaf(out.leaves, CertifyLeaf::kProved, x);
        continue;
      }
      // The centre itself is in R with V̇ ≥ 0 (and outside N): a counterexample.
      const bool centre_in_n = inside_local(x, true);
      const Ball v_mid = v.p.value(h.data());
      // V̇ at the centre for the model's own F: widened by Σ ∂_iV·[±|F(SEP)|].
      Ball vdot_model = vdot_mid;
      for (size_t e = 0; e < n; ++e) vdot_model = vdot_model + gm[e] * Ball(0.0, field_.defect());
      const bool refuted = !centre_in_n && vdot_model.lower() >= 0 && v_mid.upper() <= c;
      if (refuted && !out.counterexample)
        out.counterexample =
            CertifyCounterexample{c,
                                  std::vector<double>(x.mid.begin(), x.mid.begin() + n_),
                                  v_mid.lower(),
                                  v_mid.upper(),
                                  vdot_model.lower(),
                                  vdot_model.upper()};
      if (refuted || x.depth >= o_.max_depth) {
        record(out.failing, out.failing_count, x, vdot, "vdot",
               refuted ? internal::kCounterexampleWhy
                       : internal::undecided_why(x.mid.data(), x.rad.data(), local_.n.data(), n_,
                                                 o_.max_depth));
        if (stop_at_first_failure || static_cast<int>(out.failing.size()) >= o_.max_failing)
          return out;
        continue;
      }
      const std::array<Box, 2> h = halves(x, b);
      stack.insert(stack.end(), h.begin(), h.end());
    }
    return out;
  }

  const Polynomial V_;
  const BallPolynomial balls_;
  const FieldN field_;
  const std::vector<double> A_;  // ∂f(0), row-major (the Jacobian's midpoints, taken as exact)
  const BallPolynomial flow_;    // ∇V·(A x)
};

}  // namespace

std::unique_ptr<internal::CertifyKernel> internal::tape_kernel(const TapeForm& post,
                                                               const Eigen::VectorXd& sep,
                                                               const Polynomial& V,
                                                               const CertifyOptions& options) {
  return std::make_unique<TapeProver>(post, sep, V, options);
}

}  // namespace lyapkit
