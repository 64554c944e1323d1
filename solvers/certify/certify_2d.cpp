// The 2-D prover of certify() (solvers/certify/certify.h) for the built-in GFL model: the
// post-fault field of SPEC §1 eq. (3) in balls with rigorous sin/cos (BallField), V in its dense
// bivariate layout, per-cell certificate trees shared across the levels of a search.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>

#include "lib/error.h"
#include "lib/parallel_internal.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/units.h"
#include "solvers/certify/ball_2d_internal.h"
#include "solvers/certify/certify_kernel_internal.h"
#include "solvers/level/critical_level.h"

namespace lyapkit {

using internal::Ball;
using internal::BallField;
using internal::BallPolynomial2;
using internal::Box;

namespace {

constexpr int kBoxRays = 720;     // rays of the extent of {V ≤ c}
constexpr int kGridCells = 64;    // cells of B's grid per axis
constexpr int kExcludeDepth = 8;  // halvings of a cell to prove V > c on it

// λmin and λmax of a symmetric 2×2 matrix [[a, b], [b, d]] of balls.
std::array<Ball, 2> eigenvalues(const Ball& a, const Ball& b, const Ball& d) {
  const Ball h = (a + d) * Ball(0.5), e = (a - d) * Ball(0.5);
  const Ball root = internal::sqrt(e * e + b * b);
  return {h - root, h + root};
}

// (c): W = xᵀPx with AᵀP + PA = −I (P solved in doubles, every bound checked in balls).
LocalCertificate local_certificate(const BallField& field) {
  const auto [a_ball, b_ball] = field.linear();
  const double a = 0.5 * (a_ball.lower() + a_ball.upper());
  const double b = 0.5 * (b_ball.lower() + b_ball.upper());
  if (!(a < 0 && b < 0))
    throw Error("certify: the linearisation at the SEP is not Hurwitz; no local certificate");
  // A = [[0, 1], [a, b]]: 2aq = −1, 2(q + bs) = −1, p + bq + as = 0.
  const double q = -0.5 / a, s = (-0.5 - q) / b, p = -a * s - b * q;
  const Ball P11(p), P12(q), P22(s);
  // S = −(AᵀP + PA) ≈ I.
  const Ball S11 = -(Ball(2.0) * a_ball * P12);
  const Ball S12 = -(a_ball * P22 + P11 + b_ball * P12);
  const Ball S22 = -(Ball(2.0) * (P12 + b_ball * P22));
  const double s_min = eigenvalues(S11, S12, S22)[0].lower();
  const auto p_eig = eigenvalues(P11, P12, P22);
  const double p_min = p_eig[0].lower();
  if (!(s_min > 0 && p_min > 0))
    throw Error("certify: the quadratic local certificate is not positive definite (a bug?)");
  // f1 = x2 exactly, so f − Ax = (0, r) with |r| ≤ K|x|²: Ẇ = −xᵀSx + 2 (Px)₂ r ≤ −s_min|x|² +
  // 2 |P₂| K |x|³ < 0 for 0 < |x| < ρ, |P₂| = |(P12, P22)| the row that meets r; E = {W ≤ w0}
  // has |x| ≤ ρ/2.
  const Ball p2 = internal::sqrt(P12 * P12 + P22 * P22);
  const Ball rho = Ball(s_min) / (Ball(2.0) * p2 * field.remainder_constant());
  const Ball half = rho * Ball(0.5);
  const double w0 = (Ball(p_min) * half * half).lower();
  // N = [−n1, n1] × [−n2, n2] with n_d = t/√P_dd, the box of E's shape: W ≤ t²(2 + 2|P12|/√(P11
  // P22)) ≤ w0 at its corners, hence on N (W is convex).
  const Ball r11 = internal::sqrt(P11), r22 = internal::sqrt(P22);
  const Ball spread = Ball(2.0) + Ball(2.0) * Ball(std::abs(q)) / (r11 * r22);
  const double t = 0.999 * internal::sqrt(Ball(w0) / spread).lower();
  const double n1 = (Ball(t) / r11).lower(), n2 = (Ball(t) / r22).lower();
  const Ball corner = P11 * Ball(n1) * Ball(n1) + Ball(2.0 * std::abs(q)) * Ball(n1) * Ball(n2) +
                      P22 * Ball(n2) * Ball(n2);
  if (!(w0 > 0 && n1 > 0 && n2 > 0 && corner.upper() <= w0))
    throw Error("certify: the local certificate's neighbourhood is empty (a bug?)");
  Eigen::Matrix2d P;
  P << p, q, q, s;
  return {P, w0, {n1, n2}, rho.lower()};
}

// A box of a cell's tree of halvings (the root is the cell) with its enclosures, which do not
// depend on c: a later level walks the tree and evaluates only the boxes no level has reached,
// examining the same boxes in the same order as a fresh run. (a) and (b) split alike and share it.
struct TreeNode {
  bool has_v = false, has_vdot = false;
  double v_lo = 0, v_mid_hi = 0;                     // V on the box (centred form), at its centre
  double vdot_lo = 0, vdot_hi = 0, vdot_mid_lo = 0;  // V̇ on the box, at its centre
  std::unique_ptr<std::array<TreeNode, 2>> halves;   // lower, upper; made by the first split
};
// A box to examine and its node.
using Entry = std::pair<Box, TreeNode*>;

// What the proofs keep of one cell of the grid across levels: its tree, and the coefficients of V
// shifted to its centre (empty until first needed).
struct CellCache {
  TreeNode tree;
  std::vector<Ball> shift;
};

// The enclosure m + g1·[±r1] + g2·[±r2] (centred form).
Ball centred(const Ball& at_mid, const Ball& g1, const Ball& g2, const Box& x) {
  return at_mid + g1 * Ball(0.0, x.rad[0]) + g2 * Ball(0.0, x.rad[1]);
}

// What is known of one cell of the fixed grid from earlier levels (certify_memo_internal.h), with
// the resolved tree's counts and the failure.
struct CellMemo : internal::CellFacts {
  long boxes = 0, proved = 0, discarded = 0, local = 0;
  int depth = 0;
  CertifyBox failure;
  std::optional<CertifyCounterexample> counterexample;  // the failure's, if it is one
};

// The 2-D prover: V's dense layout in balls, per-cell certificate trees shared across the levels
// of a search.
class SwingProver : public internal::CellProver<CellMemo> {
 public:
  SwingProver(const SwingForm& post, const Eigen::VectorXd& sep, const Polynomial& V,
              const CertifyOptions& options)
      : CellProver(2, kGridCells, "the first level", {{0, 0}, {0, 0}, {0, 0}, {}}, {{0, 0}, {0, 0}},
                   options),
        V_(V),
        dense_(dense2(V, "certify")),
        balls_(dense_),
        field_(post, sep[0]) {
    local_ = local_certificate(field_);
  }

  // The built-in's eCCT (Table III): the first V = c_certified crossing, event located.
  EcctRegion ecct_region(const FaultScenario&, const Polynomial&,
                         const CertifyResult& r) const override {
    return EcctRegion::level_crossing([V = dense_](const Vec2& x) { return V.value(x[0], x[1]); },
                                      *r.c_certified);
  }
  double pm_defect() const override { return field_.pm_defect(); }

 private:
  // The extent of the star-shaped part of {V ≤ c} on kBoxRays rays.
  bool extent(double c, CertifyProof& proof, std::vector<double>& lo,
              std::vector<double>& hi) override {
    const CriticalLevelOptions rays;
    for (int k = 0; k < kBoxRays; ++k) {
      const double theta = 2.0 * kPi * k / kBoxRays;
      const std::optional<double> r = level_crossing(V_, c, theta, rays);
      if (!r) {
        // The ray's end, where V < c still: a failing "boundary" point.
        Box end;
        end.mid = {rays.delta_max * std::cos(theta), rays.omega_max * std::sin(theta)};
        record(proof.failing, proof.failing_count, end, Shifted(balls_, end).value(end), "boundary",
               "V < c up to the search box on its ray");
        proof.message = fmt::format(
            "not decided: V < {} up to the search box (|x1| <= {} rad, |x2| <= {} rad/s) at "
            "angle {:.4f} "
            "rad: no bounded region",
            c, rays.delta_max, rays.omega_max, theta);
        return false;
      }
      const double x[2] = {*r * rays.delta_max * std::cos(theta),
                           *r * rays.omega_max * std::sin(theta)};
      for (int d = 0; d < 2; ++d) {
        lo[d] = std::min(lo[d], x[d]);
        hi[d] = std::max(hi[d], x[d]);
      }
    }
    if (!(hi[0] > lo[0] && hi[1] > lo[1])) {  // the crossings at r = 0: cells of width 0
      proof.message = fmt::format(
          "not decided: {{V <= {}}} is too small for the grid: its extent on the rays, {} rad "
          "by {} rad/s, is below their resolution",
          c, hi[0] - lo[0], hi[1] - lo[1]);
      return false;
    }
    return true;
  }

  void start_grid(const CellGrid& g) override { cells_ = std::vector<CellCache>(cell_count(g)); }
  void fix_grid(const CellGrid& g) override {
    if (!o_.record_leaves) memo_.assign(cell_count(g), CellMemo{});
  }

  // Whether the memo decides cell id at level c: resolved (true, *failed false) or failed.
  bool memo_decides(size_t id, double c, bool* failed) const {
    return !memo_.empty() && memo_[id].decides_tree(c, failed);
  }

  // (b) on the cells of B, the one of the last failure first (a failing level fails fast), on
  // this thread from the cells' trees, after warm_up has evaluated their boxes on
  // options.threads threads: counts, box lists and the memo do not depend on the threads.
  void prove_cells(double c, CertifyProof& proof, bool stop) override {
    const CellGrid& b = proof.cells;
    std::vector<size_t> order;
    for (size_t id = 0; id < b.in.size(); ++id)
      if (b.in[id]) order.push_back(id);
    if (last_failure_) {
      const auto first = std::find_if(order.begin(), order.end(), [&](size_t id) {
        const Box x = cell(b, id);
        return std::abs((*last_failure_)[0] - x.mid[0]) <= x.rad[0] &&
               std::abs((*last_failure_)[1] - x.mid[1]) <= x.rad[1];
      });
      if (first != order.end()) std::rotate(order.begin(), first, first + 1);
    }
    if (o_.threads_or_default() > 1) warm_up(order, b, c, stop);
    stop_.check();
    for (size_t k = 0; k < order.size(); ++k) {
      if (!proof.message.empty() || (stop && proof.failing_count > 0)) break;
      prove_cell(order[k], cell(b, order[k]), c, proof, stop);
    }
    if (!proof.failing.empty())
      last_failure_ = {proof.failing[0].centre[0], proof.failing[0].centre[1]};
  }

  // Evaluates into the trees, on options.threads threads, the boxes that (b) at level c examines
  // in the cells of `order` that the memo does not decide: each cell's branch-and-bound as on its
  // own (with its own failing-box cap and box budget), a thread out of work taking the largest
  // pending box of a busy one. With stop, no cell after a failing one in `order` is started.
  void warm_up(const std::vector<size_t>& order, const CellGrid& b, double c, bool stop) {
    struct Task {
      size_t k;  // in order
      std::vector<Entry> stack;
      std::shared_ptr<const Shifted> v;
    };
    std::deque<Task> tasks;
    for (size_t k = 0; k < order.size(); ++k) {
      bool failed = false;
      if (!memo_decides(order[k], c, &failed)) {
        tasks.push_back({k, {{cell(b, order[k]), &cells_[order[k]].tree}}, nullptr});
      } else if (failed && stop) {
        break;
      }
    }
    internal::TaskPool<Task> pool(std::move(tasks));
    std::atomic<size_t> first_failure{order.size()};
    pool.run(o_.threads_or_default(), [&](Task& task) {
      if ((stop && task.k > first_failure.load()) || stop_.stopping()) return;
      auto share = [&](std::vector<Entry>& stack, const std::shared_ptr<const Shifted>& v) {
        if (stack.size() < 2 || !pool.starving()) return;
        pool.add({task.k, {stack.front()}, v});
        stack.erase(stack.begin());
      };
      CertifyProof scratch;
      double min_discard = HUGE_VAL;
      branch_and_bound(cell(b, order[task.k]), cells_[order[task.k]], std::move(task.stack),
                       std::move(task.v), c, scratch, stop, min_discard, share);
      if (stop && scratch.failing_count > 0) {
        size_t seen = first_failure.load();
        while (task.k < seen && !first_failure.compare_exchange_weak(seen, task.k)) {
        }
      }
    });
  }

  // (b) on one cell of B: from the memo when it decides, else by branch-and-bound.
  void prove_cell(size_t id, const Box& x, double c, CertifyProof& proof, bool stop) {
    bool failed = false;
    if (memo_decides(id, c, &failed)) {
      const CellMemo& m = memo_[id];
      if (failed) {
        ++proof.failing_count;
        if (static_cast<int>(proof.failing.size()) < o_.max_failing)
          proof.failing.push_back(m.failure);
        if (!proof.counterexample) proof.counterexample = m.counterexample;
      } else {
        proof.boxes += m.boxes;
        proof.proved += m.proved;
        proof.discarded += m.discarded;
        proof.local += m.local;
        proof.depth = std::max(proof.depth, m.depth);
      }
      return;
    }
    const long boxes = proof.boxes, proved = proof.proved, discarded = proof.discarded,
               local = proof.local, failing = proof.failing_count;
    const int depth = proof.depth;
    double min_discard = HUGE_VAL;
    proof.depth = 0;
    std::optional<CertifyCounterexample> earlier = std::move(proof.counterexample);
    proof.counterexample.reset();  // this cell's own, for the memo
    branch_and_bound(x, cells_[id], {{x, &cells_[id].tree}}, nullptr, c, proof, stop, min_discard,
                     [](std::vector<Entry>&, const std::shared_ptr<const Shifted>&) {});
    stop_.check();  // before a cell stopped halfway is memoised
    if (!memo_.empty()) {
      CellMemo& m = memo_[id];
      if (proof.failing_count > failing) {
        m.record_tree(c, true, min_discard);
        m.failure = proof.failing.empty() ? CertifyBox{} : proof.failing.back();
        m.counterexample = proof.counterexample;
      } else if (proof.message.empty()) {
        m.record_tree(c, false, min_discard);
        m.boxes = proof.boxes - boxes;
        m.proved = proof.proved - proved;
        m.discarded = proof.discarded - discarded;
        m.local = proof.local - local;
        m.depth = proof.depth;
      }
    }
    if (earlier) proof.counterexample = std::move(earlier);
    proof.depth = std::max(proof.depth, depth);
  }

  // The halves of box y of cell x (CellProver::halves), with their nodes, lower half first.
  void split(const Box& x, const Box& y, TreeNode& node, std::vector<Entry>& stack) const {
    if (!node.halves) node.halves = std::make_unique<std::array<TreeNode, 2>>();
    const std::array<Box, 2> h = halves(y, x);
    stack.push_back({h[0], &(*node.halves)[0]});
    stack.push_back({h[1], &(*node.halves)[1]});
  }

  // (a) from the cell's tree, halved down to kExcludeDepth.
  bool above(const CellGrid& g, size_t id, double c, CertifyProof& proof, double& least) override {
    const Box x = cell(g, id);
    CellCache& cache = cells_[id];
    std::shared_ptr<const Shifted> v;
    std::vector<Entry> stack = {{x, &cache.tree}};
    std::vector<Box> pieces;
    while (!stack.empty()) {
      const auto [y, node] = stack.back();
      stack.pop_back();
      ++proof.boxes;
      TreeNode& n = *node;
      if (!n.has_v) {
        if (!v) v = shift(x, cache);
        evaluate(*v, y, -HUGE_VAL, n);
      }
      if (n.v_lo > c) {
        least = std::min(least, n.v_lo);
        pieces.push_back(y);
        continue;
      }
      if (y.depth >= kExcludeDepth || dense_.value(y.mid[0], y.mid[1]) <= c) return false;
      split(x, y, n, stack);
    }
    for (const Box& y : pieces) leaf(proof.leaves, CertifyLeaf::kBoundary, y);
    return true;
  }

  // (a): floods g.in from the SEP's cell through the cells not proved V > c. False when the
  // flood reaches the grid's border (a failing "boundary" box is recorded).
  bool flood(CellGrid& g, double c, CertifyProof& proof) override {
    if (o_.threads_or_default() > 1) warm_up_flood(g, c);
    const size_t start = origin_cell(g);
    g.in.assign(cell_count(g), 0);
    excluded_.clear();
    std::vector<char> seen(g.in.size(), 0);
    std::vector<size_t> queue = {start};
    seen[start] = 1;
    g.in[start] = 1;
    while (!queue.empty()) {
      stop_.check();
      const size_t at = queue.back();
      queue.pop_back();
      for (const long id : neighbours(g, at)) {
        if (id < 0) {
          const Box x = cell(g, at);
          record(proof.failing, proof.failing_count, x, Shifted(balls_, x).value(x), "boundary",
                 "B's flood reaches the grid's border here");
          return false;
        }
        if (seen[static_cast<size_t>(id)]) continue;
        seen[static_cast<size_t>(id)] = 1;
        if (excluded(g, static_cast<size_t>(id), c, proof)) {
          excluded_.push_back(static_cast<size_t>(id));
          continue;
        }
        g.in[static_cast<size_t>(id)] = 1;
        queue.push_back(static_cast<size_t>(id));
      }
    }
    return true;
  }

  // Evaluates into the trees, on options.threads threads, the cells that flood(g, c) tests (the
  // same set when it closes), in any order: each cell not proved V > c adds its untested
  // neighbours. Reads the memo, writes only the trees.
  void warm_up_flood(const CellGrid& g, double c) {
    std::vector<std::atomic<bool>> seen(cell_count(g));
    std::atomic<bool> border{false};
    // Marks the untested neighbours of cell id of B tested and hands them to `add`.
    auto next_to = [&](size_t id, const auto& add) {
      for (const long n : neighbours(g, id)) {
        if (n < 0) border = true;
        if (n >= 0 && !seen[static_cast<size_t>(n)].exchange(true)) add(static_cast<size_t>(n));
      }
    };
    std::deque<size_t> first;
    seen[origin_cell(g)] = true;
    next_to(origin_cell(g), [&](size_t n) { first.push_back(n); });
    internal::TaskPool<size_t> pool(std::move(first));
    pool.run(o_.threads_or_default(), [&](size_t id) {
      if (border || stop_.stopping()) return;
      bool above_c = false;
      if (!memo_decides_above(id, c, &above_c)) {
        CertifyProof scratch;
        double least = HUGE_VAL;
        above_c = above(g, id, c, scratch, least);
      }
      if (!above_c) next_to(id, [&](size_t n) { pool.add(n); });
    });
  }

  // V in h = x − (centre of a grid cell): boxes y of the cell are evaluated at h = y − centre.
  struct Shifted {
    BallPolynomial2 p;
    Ball c1, c2;
    Shifted(const BallPolynomial2& V, const Box& cell)
        : Shifted(cell, V.shifted(cell.mid[0], cell.mid[1])) {}
    // From V already shifted to the cell's centre.
    Shifted(const Box& cell, BallPolynomial2 shifted)
        : p(std::move(shifted)), c1(cell.mid[0]), c2(cell.mid[1]) {}
    // h at y's centre (a point up to rounding) and over y.
    void offsets(const Box& y, Ball& h1, Ball& h2, Ball& H1, Ball& H2) const {
      h1 = Ball(y.mid[0]) - c1;
      h2 = Ball(y.mid[1]) - c2;
      H1 = h1 + Ball(0.0, y.rad[0]);
      H2 = h2 + Ball(0.0, y.rad[1]);
    }
    Ball value(const Box& y) const {
      Ball h1, h2, H1, H2;
      offsets(y, h1, h2, H1, H2);
      const auto g = p.gradient(H1, H2);
      return centred(p.value(h1, h2), g[0], g[1], y);
    }
  };

  // V shifted to cell x, from the coefficients in its cache (kept there when first shifted).
  std::shared_ptr<const Shifted> shift(const Box& x, CellCache& cache) const {
    std::vector<Ball> known;
    {
      const std::lock_guard<std::mutex> lock(shift_mutex_);
      known = cache.shift;
    }
    if (!known.empty())
      return std::make_shared<const Shifted>(x, BallPolynomial2(balls_.degree(), std::move(known)));
    auto v = std::make_shared<const Shifted>(balls_, x);
    const std::lock_guard<std::mutex> lock(shift_mutex_);
    if (cache.shift.empty()) cache.shift = v->p.coefficients();
    return v;
  }

  // The enclosures of node n for box x (v: V shifted to x's cell): V's when not known, and V̇'s
  // when not known and V ≤ c is possible on x (c: the level in (b), −∞ in (a)).
  void evaluate(const Shifted& v, const Box& x, double c, TreeNode& n) const {
    Ball h1, h2, H1, H2;
    v.offsets(x, h1, h2, H1, H2);
    const auto g = v.p.gradient(H1, H2);
    if (!n.has_v) {
      const Ball v_mid = v.p.value(h1, h2);
      n.v_lo = centred(v_mid, g[0], g[1], x).lower();
      n.v_mid_hi = v_mid.upper();
      n.has_v = true;
    }
    if (n.has_vdot || n.v_lo > c) return;
    // V̇ = V1 f1 + V2 f2; ∂V̇/∂x1 = V11 f1 + V12 f2 + V2 ∂1f2, ∂V̇/∂x2 = V12 f1 + V1 + V22 f2 + V2
    // ∂2f2.
    const Ball m1(x.mid[0]), m2(x.mid[1]), X1(x.mid[0], x.rad[0]), X2(x.mid[1], x.rad[1]);
    const auto gm = v.p.gradient(h1, h2);
    const BallField::Jet jm = field_.jet(m1, m2);
    const Ball vdot_mid = gm[0] * jm.f[0] + gm[1] * jm.f[1];
    const auto h = v.p.hessian(H1, H2);
    const BallField::Jet jx = field_.jet(X1, X2);
    const Ball d1 = h[0] * jx.f[0] + h[1] * jx.f[1] + g[1] * jx.df2[0];
    const Ball d2 = h[1] * jx.f[0] + g[0] + h[2] * jx.f[1] + g[1] * jx.df2[1];
    const Ball vdot = centred(vdot_mid, d1, d2, x);
    n.vdot_lo = vdot.lower();
    n.vdot_hi = vdot.upper();
    n.vdot_mid_lo = vdot_mid.lower();
    n.has_vdot = true;
  }

  // A counterexample at box x's centre when V ≤ c and V̇ ≥ 0 hold there in balls (V̇ for the
  // model's P_m: widened by ∂V/∂x2·[±pm_defect]).
  std::optional<CertifyCounterexample> counterexample(const Shifted& v, const Box& x,
                                                      double c) const {
    Ball h1, h2, H1, H2;
    v.offsets(x, h1, h2, H1, H2);
    const Ball value = v.p.value(h1, h2);
    const auto g = v.p.gradient(h1, h2);
    const BallField::Jet j = field_.jet(Ball(x.mid[0]), Ball(x.mid[1]));
    const Ball vdot = g[0] * j.f[0] + g[1] * j.f[1] + g[1] * Ball(0.0, field_.pm_defect());
    if (!(value.upper() <= c && vdot.lower() >= 0)) return std::nullopt;
    return CertifyCounterexample{
        c, {x.mid[0], x.mid[1]}, value.lower(), value.upper(), vdot.lower(), vdot.upper()};
  }

  // (b): every box of cell b from `stack` on with V ≤ c somewhere is proved (V̇ < 0), inside N,
  // or split (v: V shifted to b, made when first needed); share(stack, v) may take boxes off the
  // stack's bottom. Cut short, its counts moot, once stop_ is stopping.
  template <class Share>
  void branch_and_bound(const Box& b, CellCache& cache, std::vector<Entry> stack,
                        std::shared_ptr<const Shifted> v, double c, CertifyProof& proof,
                        bool stop_at_first_failure, double& min_discard, const Share& share) const {
    while (!stack.empty() && !stop_.stopping()) {
      share(stack, v);
      if (proof.boxes >= o_.max_boxes) {
        proof.message = internal::budget_message(o_.max_boxes);
        return;
      }
      const auto [x, node] = stack.back();
      stack.pop_back();
      ++proof.boxes;
      proof.depth = std::max(proof.depth, x.depth);
      if (inside_local(x)) {
        ++proof.local;
        leaf(proof.leaves, CertifyLeaf::kLocal, x);
        continue;
      }
      TreeNode& n = *node;
      if (!n.has_v || (!n.has_vdot && n.v_lo <= c)) {
        if (!v) v = shift(b, cache);
        evaluate(*v, x, c, n);
      }
      if (n.v_lo > c) {
        min_discard = std::min(min_discard, n.v_lo);
        ++proof.discarded;
        leaf(proof.leaves, CertifyLeaf::kDiscarded, x);
        continue;
      }
      if (n.vdot_hi < 0) {
        ++proof.proved;
        leaf(proof.leaves, CertifyLeaf::kProved, x);
        continue;
      }
      // The centre itself in R with V̇ ≥ 0 (and outside N), checked at the exact point: a
      // counterexample, no need to split.
      const bool centre_in_n = inside_local(x, true);
      std::optional<CertifyCounterexample> found;
      if (!centre_in_n && n.vdot_mid_lo >= 0 && n.v_mid_hi <= c) {
        if (!v) v = shift(b, cache);
        found = counterexample(*v, x, c);
      }
      if (found || x.depth >= o_.max_depth) {
        record(proof.failing, proof.failing_count, x, n.vdot_lo, n.vdot_hi, "vdot",
               found ? internal::kCounterexampleWhy
                     : internal::undecided_why(x.mid.data(), x.rad.data(), local_.n.data(), 2,
                                               o_.max_depth));
        if (found && !proof.counterexample) proof.counterexample = std::move(found);
        if (stop_at_first_failure || static_cast<int>(proof.failing.size()) >= o_.max_failing)
          return;
        continue;
      }
      split(b, x, n, stack);
    }
  }

  const Polynomial V_;  // for level_crossing
  const Polynomial2 dense_;
  const BallPolynomial2 balls_;
  const BallField field_;
  std::optional<std::array<double, 2>> last_failure_;  // centre of the last proof's first failure
  std::vector<CellCache> cells_;    // per cell of the grid, from every level so far
  mutable std::mutex shift_mutex_;  // guards CellCache::shift
};

}  // namespace

std::unique_ptr<internal::CertifyKernel> internal::swing_kernel(const SwingForm& post,
                                                                const Eigen::VectorXd& sep,
                                                                const Polynomial& V,
                                                                const CertifyOptions& options) {
  return std::make_unique<SwingProver>(post, sep, V, options);
}

}  // namespace lyapkit
