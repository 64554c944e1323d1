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
#include "lib/poly/two_variable.h"
#include "solvers/certify/ball_2d_internal.h"
#include "solvers/certify/certify_kernel_internal.h"
#include "solvers/certify/certify_memo_internal.h"
#include "solvers/certify/certify_search_internal.h"
#include "solvers/level/critical_level.h"

namespace lyapkit {

using internal::Ball;
using internal::BallField;
using internal::BallPolynomial;

namespace {

constexpr int kBoxRays = 720;                                // rays of the extent of {V ≤ c}
constexpr int kGridCells = 64;                               // cells of B's grid per axis
constexpr std::array<double, 2> kGridMargins = {0.25, 1.0};  // of the extent, each side, in turn
constexpr int kExcludeDepth = 8;  // halvings of a cell to prove V > c on it

// B's grid: cell (i, j) is [x1_min + i h1, x1_min + (i + 1) h1] × [x2_min + j h2, x2_min + (j + 1)
// h2]; in[i * n2 + j] = 1: the cell belongs to B (CellGrid's layout).
struct Grid {
  double x1_min = 0, x2_min = 0, h1 = 0, h2 = 0;
  int n1 = 0, n2 = 0;
  std::vector<char> in;

  CellGrid cells() const { return {{x1_min, x2_min}, {h1, h2}, {n1, n2}, in}; }
};

// The local certificate (c): W = xᵀPx, E = {W ≤ w0}, N = [−n1, n1] × [−n2, n2] ⊂ E.
struct Local2 {
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  double w0 = 0;
  double n1 = 0, n2 = 0;  // rad, rad/s
  double rho = 0;         // Ẇ < 0 for 0 < |x| < rho (Euclidean, shifted coordinates)

  LocalCertificate certificate() const { return {P, w0, {n1, n2}, rho}; }
};

// λmin and λmax of a symmetric 2×2 matrix [[a, b], [b, d]] of balls.
std::array<Ball, 2> eigenvalues(const Ball& a, const Ball& b, const Ball& d) {
  const Ball h = (a + d) * Ball(0.5), e = (a - d) * Ball(0.5);
  const Ball root = internal::sqrt(e * e + b * b);
  return {h - root, h + root};
}

// (c): W = xᵀPx with AᵀP + PA = −I (P solved in doubles, every bound checked in balls).
Local2 local_certificate(const BallField& field) {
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
  Local2 local;
  local.P << p, q, q, s;
  local.w0 = w0;
  local.n1 = n1;
  local.n2 = n2;
  local.rho = rho.lower();
  return local;
}

// One box of the branch-and-bound: x_d ∈ mid[d] ± rad[d].
struct Cell {
  double mid[2], rad[2];
  int depth;
};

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
using Entry = std::pair<Cell, TreeNode*>;

// What the proofs keep of one cell of the grid across levels: its tree, and the coefficients of V
// shifted to its centre (empty until first needed).
struct CellCache {
  TreeNode tree;
  std::vector<Ball> shift;
};

// The enclosure m + g1·[±r1] + g2·[±r2] (centred form).
Ball centred(const Ball& at_mid, const Ball& g1, const Ball& g2, const Cell& x) {
  return at_mid + g1 * Ball(0.0, x.rad[0]) + g2 * Ball(0.0, x.rad[1]);
}

class Prover {
 public:
  Prover(const Polynomial2& V, const BallField& field, const Local2& local,
         const CertifyOptions& options)
      : V_{V, BallPolynomial(V)},
        field_(field),
        local_(local),
        o_(options),
        stop_(options.should_stop) {}

  // B at level c: the cells of a kGridCells² grid over the extent of the star-shaped part of
  // {V ≤ c} (kBoxRays rays, widened by a margin) reached from the SEP's cell through cells not
  // proved V > c. The cells next to B are proved V > c, so V > c on ∂B (a); then (b) on B.
  // Throws Cancelled once options.should_stop says so.
  void prove(double c, CertifyProof& proof, bool stop_at_first_failure) {
    stop_.check();
    proof.level = c;
    proof.cells = Grid{}.cells();
    proof.box = {{0, 0}, {0, 0}};
    std::vector<Grid> grids;
    if (grid_) {
      grids.push_back(*grid_);
    } else {
      const CriticalLevelOptions rays;
      const PolynomialN graded_V = graded(V_.polynomial);
      double lo[2] = {0, 0}, hi[2] = {0, 0};
      for (int k = 0; k < kBoxRays; ++k) {
        const double theta = 2.0 * kPi * k / kBoxRays;
        const std::optional<double> r = level_crossing(graded_V, c, theta, rays);
        if (!r) {
          // The ray's end, where V < c still: a failing "boundary" point.
          const Cell end{
              {rays.delta_max * std::cos(theta), rays.omega_max * std::sin(theta)}, {0.0, 0.0}, 0};
          record(proof, end, Shifted(V_.balls, end).value(end), "boundary",
                 "V < c up to the search box on its ray");
          proof.message = fmt::format(
              "not decided: V < {} up to the search box (|x1| <= {} rad, |x2| <= {} rad/s) at "
              "angle {:.4f} "
              "rad: no bounded region",
              c, rays.delta_max, rays.omega_max, theta);
          return;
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
        return;
      }
      for (double margin : kGridMargins) {
        Grid g;
        g.n1 = g.n2 = kGridCells;
        g.h1 = (hi[0] - lo[0]) * (1 + 2 * margin) / kGridCells;
        g.h2 = (hi[1] - lo[1]) * (1 + 2 * margin) / kGridCells;
        g.x1_min = lo[0] - margin * (hi[0] - lo[0]);
        g.x2_min = lo[1] - margin * (hi[1] - lo[1]);
        grids.push_back(g);
      }
    }
    for (Grid& g : grids) {
      if (!grid_) cells_ = std::vector<CellCache>(static_cast<size_t>(g.n1 * g.n2));
      proof.leaves.clear();
      proof.failing.clear();
      proof.failing_count = 0;
      const bool closed = flood(g, c, proof);
      proof.cells = g.cells();
      if (!closed) continue;
      if (!grid_) {  // later levels of this search reuse the grid and what is known per cell
        grid_ = g;
        memo_.assign(static_cast<size_t>(g.n1 * g.n2), CellMemo{});
      }
      const Grid& b = g;
      proof.box_found = true;
      proof.box = proof.cells.bounding_box();
      auto more = [&] {
        return proof.message.empty() && !(stop_at_first_failure && proof.failing_count > 0);
      };
      // The cells of B, the one of the last failure first (a failing level fails fast).
      std::vector<size_t> order;
      for (size_t id = 0; id < b.in.size(); ++id)
        if (b.in[id]) order.push_back(id);
      if (last_failure_) {
        const auto first = std::find_if(order.begin(), order.end(), [&](size_t id) {
          const Cell x = cell(b, static_cast<int>(id) / b.n2, static_cast<int>(id) % b.n2);
          return std::abs((*last_failure_)[0] - x.mid[0]) <= x.rad[0] &&
                 std::abs((*last_failure_)[1] - x.mid[1]) <= x.rad[1];
        });
        if (first != order.end()) std::rotate(order.begin(), first, first + 1);
      }
      prove_cells(order, b, c, proof, stop_at_first_failure, more);
      if (!proof.failing.empty())
        last_failure_ = {proof.failing[0].centre[0], proof.failing[0].centre[1]};
      proof.certified = proof.failing_count == 0 && proof.message.empty();
      if (proof.certified)
        proof.message = fmt::format(
            "V > c next to B ({} cells); V' < 0 proved on {} boxes, {} discarded (V > c), {} "
            "inside the local neighbourhood",
            proof.cells.count(), proof.proved, proof.discarded, proof.local);
      else if (proof.message.empty())
        proof.message = internal::failure_message(proof, o_.max_depth);
      return;
    }
    proof.message = fmt::format(
        "not decided: no B: the cells with V <= c possible reach the border of the grid (margins "
        "up to {}x the "
        "extent of the first level)",
        kGridMargins.back());
  }

 private:
  struct Poly {
    const Polynomial2& polynomial;
    BallPolynomial balls;
  };

  // What is known of one cell of the fixed grid from earlier levels (certify_memo_internal.h),
  // with the resolved tree's counts and the failure.
  struct CellMemo : internal::CellFacts {
    long boxes = 0, proved = 0, discarded = 0, local = 0;
    int depth = 0;
    CertifyBox failure;
    std::optional<CertifyCounterexample> counterexample;  // the failure's, if it is one
  };
  bool memo_on() const { return !memo_.empty() && !o_.record_leaves; }

 public:
  // After a certified proof: the level below which the same cells and trees prove R too (the
  // least of the cells' resolved_below and the excluded neighbours' excluded_below); the
  // proof's own level when nothing is memoised.
  double valid_below(const CertifyProof& proof) const {
    if (!memo_on() || !proof.certified) return proof.level;
    return internal::valid_below(proof.level, proof.cells.in, excluded_, memo_);
  }

 private:
  // Whether the memo decides cell id at level c: resolved (true, *failed false) or failed.
  bool memo_decides(size_t id, double c, bool* failed) const {
    return memo_on() && memo_[id].decides_tree(c, failed);
  }

  // (b) on the cells of B in `order` while more(), on this thread from the cells' trees, after
  // warm_up has evaluated their boxes on options.threads threads: counts, box lists and the memo
  // do not depend on the threads.
  template <class More>
  void prove_cells(const std::vector<size_t>& order, const Grid& b, double c, CertifyProof& proof,
                   bool stop, const More& more) {
    if (o_.threads_or_default() > 1) warm_up(order, b, c, stop);
    stop_.check();
    for (size_t k = 0; k < order.size() && more(); ++k)
      prove_cell(order[k], cell(b, order[k]), c, proof, stop);
  }

  // Evaluates into the trees, on options.threads threads, the boxes that (b) at level c examines
  // in the cells of `order` that the memo does not decide: each cell's branch-and-bound as on its
  // own (with its own failing-box cap and box budget), a thread out of work taking the largest
  // pending box of a busy one. With stop, no cell after a failing one in `order` is started.
  void warm_up(const std::vector<size_t>& order, const Grid& b, double c, bool stop) {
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
  void prove_cell(size_t id, const Cell& x, double c, CertifyProof& proof, bool stop) {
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
    if (memo_on()) {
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

  // Whether the memo decides (a) on cell id at level c: V > c on it (true, *above_c true) or not.
  bool memo_decides_above(size_t id, double c, bool* above_c) const {
    return memo_on() && memo_[id].decides_exclusion(c, above_c);
  }

  // (a) on one cell next to the flood: V > c on it, from the memo when it decides.
  bool excluded(size_t id, const Cell& x, double c, CertifyProof& proof) {
    bool above_memo = false;
    if (memo_decides_above(id, c, &above_memo)) {
      if (above_memo) proof.boxes += memo_[id].exclude_boxes;
      return above_memo;
    }
    const long boxes = proof.boxes;
    double least = HUGE_VAL;
    const bool above_c = above(x, c, proof, least, cells_[id]);
    if (memo_on()) memo_[id].record_exclusion(c, above_c, least, proof.boxes - boxes);
    return above_c;
  }

  // A failing box x whose enclosure (of V̇ or V, per kind) is [lo, hi], not decided for `why`.
  void record(CertifyProof& proof, const Cell& x, double lo, double hi, const char* kind,
              std::string why) const {
    ++proof.failing_count;
    if (static_cast<int>(proof.failing.size()) < o_.max_failing)
      proof.failing.push_back(
          {{x.mid[0], x.mid[1]}, {2 * x.rad[0], 2 * x.rad[1]}, lo, hi, kind, std::move(why)});
  }
  void record(CertifyProof& proof, const Cell& x, const Ball& enclosure, const char* kind,
              std::string why) const {
    record(proof, x, enclosure.lower(), enclosure.upper(), kind, std::move(why));
  }

  void leaf(CertifyProof& proof, CertifyLeaf::Kind kind, const Cell& x) const {
    if (o_.record_leaves)
      proof.leaves.push_back({kind, {x.mid[0], x.mid[1]}, {x.rad[0], x.rad[1]}});
  }

  static Cell cell(const Grid& g, size_t id) {
    return cell(g, static_cast<int>(id) / g.n2, static_cast<int>(id) % g.n2);
  }
  static Cell cell(const Grid& g, int i, int j) {
    Cell x;
    x.rad[0] = 0.5 * g.h1;
    x.rad[1] = 0.5 * g.h2;
    x.mid[0] = g.x1_min + (i + 0.5) * g.h1;
    x.mid[1] = g.x2_min + (j + 0.5) * g.h2;
    x.depth = 0;
    return x;
  }

  // The halves of box y of cell x along the side that is longer relative to x, with their nodes,
  // pushed lower half first.
  static void split(const Cell& x, const Cell& y, TreeNode& node, std::vector<Entry>& stack) {
    if (!node.halves) node.halves = std::make_unique<std::array<TreeNode, 2>>();
    const int d = y.rad[0] / x.rad[0] >= y.rad[1] / x.rad[1] ? 0 : 1;
    Cell half = y;
    half.rad[d] *= 0.5;
    half.depth = y.depth + 1;
    half.mid[d] = y.mid[d] - half.rad[d];
    stack.push_back({half, &(*node.halves)[0]});
    half.mid[d] = y.mid[d] + half.rad[d];
    stack.push_back({half, &(*node.halves)[1]});
  }

  // Whether V > c on the whole closed cell x (halved down to kExcludeDepth); its pieces become
  // kBoundary leaves only when it is.
  bool above(const Cell& x, double c, CertifyProof& proof, double& least, CellCache& cache) const {
    std::shared_ptr<const Shifted> v;
    std::vector<Entry> stack = {{x, &cache.tree}};
    std::vector<Cell> pieces;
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
      if (y.depth >= kExcludeDepth || V_.polynomial.value(y.mid[0], y.mid[1]) <= c) return false;
      split(x, y, n, stack);
    }
    for (const Cell& y : pieces) leaf(proof, CertifyLeaf::kBoundary, y);
    return true;
  }

  // (a): floods g.in from the SEP's cell through the cells not proved V > c. False when the
  // flood reaches the grid's border (a failing "boundary" box is recorded).
  bool flood(Grid& g, double c, CertifyProof& proof) {
    if (o_.threads_or_default() > 1) warm_up_flood(g, c);
    const size_t start = sep_cell(g);
    g.in.assign(static_cast<size_t>(g.n1 * g.n2), 0);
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
          const Cell x = cell(g, at);
          record(proof, x, Shifted(V_.balls, x).value(x), "boundary",
                 "B's flood reaches the grid's border here");
          return false;
        }
        if (seen[static_cast<size_t>(id)]) continue;
        seen[static_cast<size_t>(id)] = 1;
        if (excluded(static_cast<size_t>(id), cell(g, static_cast<size_t>(id)), c, proof)) {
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
  void warm_up_flood(const Grid& g, double c) {
    std::vector<std::atomic<bool>> seen(static_cast<size_t>(g.n1 * g.n2));
    std::atomic<bool> border{false};
    // Marks the untested neighbours of cell id of B tested and hands them to `add`.
    auto next_to = [&](size_t id, const auto& add) {
      for (const long n : neighbours(g, id)) {
        if (n < 0) border = true;
        if (n >= 0 && !seen[static_cast<size_t>(n)].exchange(true)) add(static_cast<size_t>(n));
      }
    };
    std::deque<size_t> first;
    seen[sep_cell(g)] = true;
    next_to(sep_cell(g), [&](size_t n) { first.push_back(n); });
    internal::TaskPool<size_t> pool(std::move(first));
    pool.run(o_.threads_or_default(), [&](size_t id) {
      if (border || stop_.stopping()) return;
      bool above_c = false;
      if (!memo_decides_above(id, c, &above_c)) {
        CertifyProof scratch;
        double least = HUGE_VAL;
        above_c = above(cell(g, id), c, scratch, least, cells_[id]);
      }
      if (!above_c) next_to(id, [&](size_t n) { pool.add(n); });
    });
  }

  static size_t sep_cell(const Grid& g) {
    const int i0 = static_cast<int>(std::floor(-g.x1_min / g.h1));
    const int j0 = static_cast<int>(std::floor(-g.x2_min / g.h2));
    return static_cast<size_t>(i0 * g.n2 + j0);
  }

  // The cells right of, left of, above and below cell id, in this order; −1 past the border.
  static std::array<long, 4> neighbours(const Grid& g, size_t id) {
    const int i = static_cast<int>(id) / g.n2, j = static_cast<int>(id) % g.n2;
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    std::array<long, 4> n;
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k], b = j + dj[k];
      n[static_cast<size_t>(k)] = a < 0 || b < 0 || a >= g.n1 || b >= g.n2 ? -1 : a * g.n2 + b;
    }
    return n;
  }

  // V in h = x − (centre of a grid cell): boxes y of the cell are evaluated at h = y − centre.
  struct Shifted {
    BallPolynomial p;
    Ball c1, c2;
    Shifted(const BallPolynomial& V, const Cell& cell)
        : Shifted(cell, V.shifted(cell.mid[0], cell.mid[1])) {}
    // From V already shifted to the cell's centre.
    Shifted(const Cell& cell, BallPolynomial shifted)
        : p(std::move(shifted)), c1(cell.mid[0]), c2(cell.mid[1]) {}
    // h at y's centre (a point up to rounding) and over y.
    void offsets(const Cell& y, Ball& h1, Ball& h2, Ball& H1, Ball& H2) const {
      h1 = Ball(y.mid[0]) - c1;
      h2 = Ball(y.mid[1]) - c2;
      H1 = h1 + Ball(0.0, y.rad[0]);
      H2 = h2 + Ball(0.0, y.rad[1]);
    }
    Ball value(const Cell& y) const {
      Ball h1, h2, H1, H2;
      offsets(y, h1, h2, H1, H2);
      const auto g = p.gradient(H1, H2);
      return centred(p.value(h1, h2), g[0], g[1], y);
    }
  };

  // V shifted to cell x, from the coefficients in its cache (kept there when first shifted).
  std::shared_ptr<const Shifted> shift(const Cell& x, CellCache& cache) const {
    std::vector<Ball> known;
    {
      const std::lock_guard<std::mutex> lock(shift_mutex_);
      known = cache.shift;
    }
    if (!known.empty())
      return std::make_shared<const Shifted>(x,
                                             BallPolynomial(V_.balls.degree(), std::move(known)));
    auto v = std::make_shared<const Shifted>(V_.balls, x);
    const std::lock_guard<std::mutex> lock(shift_mutex_);
    if (cache.shift.empty()) cache.shift = v->p.coefficients();
    return v;
  }

  bool inside_local(const Cell& x) const {
    return std::abs(x.mid[0]) + x.rad[0] <= local_.n1 && std::abs(x.mid[1]) + x.rad[1] <= local_.n2;
  }

  // The enclosures of node n for box x (v: V shifted to x's cell): V's when not known, and V̇'s
  // when not known and V ≤ c is possible on x (c: the level in (b), −∞ in (a)).
  void evaluate(const Shifted& v, const Cell& x, double c, TreeNode& n) const {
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
  std::optional<CertifyCounterexample> counterexample(const Shifted& v, const Cell& x,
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
  void branch_and_bound(const Cell& b, CellCache& cache, std::vector<Entry> stack,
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
        leaf(proof, CertifyLeaf::kLocal, x);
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
        leaf(proof, CertifyLeaf::kDiscarded, x);
        continue;
      }
      if (n.vdot_hi < 0) {
        ++proof.proved;
        leaf(proof, CertifyLeaf::kProved, x);
        continue;
      }
      // The centre itself in R with V̇ ≥ 0 (and outside N), checked at the exact point: a
      // counterexample, no need to split.
      const bool centre_in_n = std::abs(x.mid[0]) <= local_.n1 && std::abs(x.mid[1]) <= local_.n2;
      std::optional<CertifyCounterexample> found;
      if (!centre_in_n && n.vdot_mid_lo >= 0 && n.v_mid_hi <= c) {
        if (!v) v = shift(b, cache);
        found = counterexample(*v, x, c);
      }
      if (found || x.depth >= o_.max_depth) {
        const double n_box[2] = {local_.n1, local_.n2};
        record(proof, x, n.vdot_lo, n.vdot_hi, "vdot",
               found ? internal::kCounterexampleWhy
                     : internal::undecided_why(x.mid, x.rad, n_box, 2, o_.max_depth));
        if (found && !proof.counterexample) proof.counterexample = std::move(found);
        if (stop_at_first_failure || static_cast<int>(proof.failing.size()) >= o_.max_failing)
          return;
        continue;
      }
      split(b, x, n, stack);
    }
  }

  Poly V_;
  std::optional<std::array<double, 2>> last_failure_;  // centre of the last proof's first failure
  std::optional<Grid> grid_;        // fixed by the first level whose flood closed
  std::vector<CellMemo> memo_;      // per cell of grid_
  std::vector<size_t> excluded_;    // the cells next to the last flood, proved V > c
  std::vector<CellCache> cells_;    // per cell of the grid, from every level so far
  mutable std::mutex shift_mutex_;  // guards CellCache::shift
  const BallField& field_;
  const Local2& local_;
  const CertifyOptions& o_;
  internal::StopFlag stop_;
};

// The 2-D prover with what it shares across levels.
class SwingKernel : public internal::CertifyKernel {
 public:
  SwingKernel(const GflSystem& post, const Eigen::VectorXd& sep, const PolynomialN& V,
              const CertifyOptions& options)
      : V_(dense2(V, "certify")),
        field_(post.stage(), sep[0]),
        local2_(local_certificate(field_)),
        local_(local2_.certificate()),
        prover_(V_, field_, local2_, options) {}
  void prove(double c, CertifyProof& proof, bool stop_at_first_failure) override {
    prover_.prove(c, proof, stop_at_first_failure);
  }
  double valid_below(const CertifyProof& proof) const override {
    return prover_.valid_below(proof);
  }
  // The built-in's eCCT (Table III): the first V = c_certified crossing, event located.
  EcctRegion ecct_region(const FaultScenario&, const PolynomialN&,
                         const CertifyResult& r) const override {
    return EcctRegion::level_crossing([V = V_](const Vec2& x) { return V.value(x[0], x[1]); },
                                      *r.c_certified);
  }
  const LocalCertificate& local() const override { return local_; }
  double pm_defect() const override { return field_.pm_defect(); }

 private:
  Polynomial2 V_;
  BallField field_;
  Local2 local2_;
  LocalCertificate local_;
  Prover prover_;
};

}  // namespace

std::unique_ptr<internal::CertifyKernel> internal::swing_kernel(const GflSystem& post,
                                                                const Eigen::VectorXd& sep,
                                                                const PolynomialN& V,
                                                                const CertifyOptions& options) {
  return std::make_unique<SwingKernel>(post, sep, V, options);
}

}  // namespace lyapkit
