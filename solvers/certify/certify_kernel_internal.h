// The provers behind certify() (solvers/certify/certify.h), one per ball enclosure of the
// post-fault dynamics; what the one driver (the level search, the eCCT, the words) asks of them
// (CertifyKernel); and what the two share (CellProver): boxes of n ≤ kMaxCertifyStates states,
// B's grid over the extent of {V ≤ c}, the proof at one level (B by the flood of (a), then (b)
// on its cells) and what a proof records of its boxes. A prover brings its ball field: the
// extent, the flood and (b). Internal to solvers/certify/.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/system.h"
#include "solvers/certify/ball_arithmetic_internal.h"
#include "solvers/certify/certify.h"
#include "solvers/certify/certify_memo_internal.h"
#include "solvers/certify/certify_search_internal.h"

namespace lyapkit::internal {

class CertifyKernel {
 public:
  virtual ~CertifyKernel() = default;
  // The proof at level c into `proof` (with stop_at_first_failure: stops at the first failing
  // box). Later calls reuse the grid and what is known per cell. Throws Cancelled.
  virtual void prove(double c, CertifyProof& proof, bool stop_at_first_failure) = 0;
  // After a proof: the level below which the same cells and trees prove R too, at least the
  // proof's own level (that level itself when the proof failed or nothing is memoised).
  virtual double valid_below(const CertifyProof& proof) const = 0;
  // The region of the eCCT at r.c_certified.
  virtual EcctRegion ecct_region(const FaultScenario& scenario, const Polynomial& V,
                                 const CertifyResult& r) const = 0;
  virtual const LocalCertificate& local() const = 0;
  // An upper bound of |F(SEP)| (the 2-D prover: |P_m − P_e sin α|, rad/s²).
  virtual double pm_defect() const = 0;
};

// The 2-D prover (certify_2d.cpp): the swing form's analytic ball field of eq. (3) about `sep`.
std::unique_ptr<CertifyKernel> swing_kernel(const SwingForm& post, const Eigen::VectorXd& sep,
                                            const Polynomial& V, const CertifyOptions& options);
// The n-state prover (certify_tapes.cpp): the stage's compiled tapes in balls.
std::unique_ptr<CertifyKernel> tape_kernel(const TapeForm& post, const Eigen::VectorXd& sep,
                                           const Polynomial& V, const CertifyOptions& options);

// One box of a branch-and-bound: x_d ∈ mid[d] ± rad[d], d < n.
struct Box {
  std::array<double, kMaxCertifyStates> mid{}, rad{};
  int depth = 0;
};

// The prover of certify() on a grid of cells; Memo: what it knows of one cell of its fixed grid
// from earlier levels (a CellFacts).
template <class Memo>
class CellProver : public CertifyKernel {
 public:
  // B at level c: the cells of a grid over the extent of {V ≤ c} (widened by each margin in
  // turn; from the first level whose flood closes on, that grid) reached from the SEP's cell
  // through cells not proved V > c. The cells next to B are proved V > c, so V > c on ∂B (a);
  // then (b) on B. Throws Cancelled once options.should_stop says so.
  void prove(double c, CertifyProof& proof, bool stop_at_first_failure) override {
    stop_.check();
    proof.level = c;
    proof.cells = blank_cells_;
    proof.box = blank_box_;
    std::vector<CellGrid> grids;
    if (grid_) {
      grids.push_back(*grid_);
    } else {
      std::vector<double> lo(static_cast<size_t>(n_), 0.0), hi = lo;
      if (!extent(c, proof, lo, hi)) return;
      for (double margin : kGridMargins) {
        CellGrid g;
        for (size_t d = 0; d < lo.size(); ++d) {
          const double w = hi[d] - lo[d];
          g.n.push_back(grid_cells_);
          g.h.push_back(w * (1 + 2 * margin) / grid_cells_);
          g.min.push_back(lo[d] - margin * w);
        }
        grids.push_back(g);
      }
    }
    for (const CellGrid& g : grids) {
      if (!grid_) start_grid(g);
      proof.cells = g;
      proof.leaves.clear();
      proof.failing.clear();
      proof.failing_count = 0;
      if (!flood(proof.cells, c, proof)) continue;
      if (!grid_) {  // later levels of this search reuse the grid and what is known per cell
        grid_ = proof.cells;
        fix_grid(proof.cells);
      }
      proof.box = proof.cells.bounding_box();
      prove_cells(c, proof, stop_at_first_failure);
      proof.certified = proof.failing_count == 0 && proof.message.empty();
      if (proof.certified)
        proof.message = fmt::format(
            "V > c next to B ({} cells); V' < 0 proved on {} boxes, {} discarded (V > c), {} "
            "inside the local neighbourhood",
            proof.cells.count(), proof.proved, proof.discarded, proof.local);
      else if (proof.message.empty())
        proof.message = failure_message(proof, o_.max_depth);
      return;
    }
    proof.message = fmt::format(
        "not decided: no B: the cells with V <= c possible reach the border of the grid (margins "
        "up to {}x the extent of {})",
        kGridMargins.back(), extent_of_);
  }

  // After a certified proof: the level below which the same B and the same trees prove R too
  // (the least resolved_below of B's cells and excluded_below of the cells next to it); the
  // proof's own level without the memo.
  double valid_below(const CertifyProof& proof) const override {
    if (memo_.empty() || !proof.certified) return proof.level;
    return internal::valid_below(proof.level, proof.cells.in, excluded_, memo_);
  }
  const LocalCertificate& local() const override { return local_; }

 protected:
  // n states, grid_cells cells per axis; extent_of: what the margins widen (for the message of
  // a grid that never closes); blank_cells, blank_box: B and its box before one is found.
  CellProver(int n, int grid_cells, const char* extent_of, CellGrid blank_cells,
             std::vector<std::array<double, 2>> blank_box, const CertifyOptions& options)
      : n_(n),
        o_(options),
        stop_(options.should_stop),
        grid_cells_(grid_cells),
        extent_of_(extent_of),
        blank_cells_(std::move(blank_cells)),
        blank_box_(std::move(blank_box)) {}

  // The extent [lo, hi] of {V ≤ c} for the first level; false (with the failure recorded in
  // proof) when there is none.
  virtual bool extent(double c, CertifyProof& proof, std::vector<double>& lo,
                      std::vector<double>& hi) = 0;
  // Before the first flood on g, a grid not yet fixed; once the first grid g closes.
  virtual void start_grid(const CellGrid& g) = 0;
  virtual void fix_grid(const CellGrid& g) = 0;
  // (a): floods g.in from the SEP's cell through the cells not proved V > c (excluded_: those
  // next to B). False when the flood reaches the grid's border (a failing "boundary" box).
  virtual bool flood(CellGrid& g, double c, CertifyProof& proof) = 0;
  // (b) on the cells of B (proof.cells).
  virtual void prove_cells(double c, CertifyProof& proof, bool stop_at_first_failure) = 0;
  // Whether V > c on the whole closed cell id of g; `least`: the least lower bound of V on its
  // pieces, which become kBoundary leaves when it holds.
  virtual bool above(const CellGrid& g, size_t id, double c, CertifyProof& proof,
                     double& least) = 0;

  // Whether the memo decides (a) on cell id at level c: V > c on it (true, *above_c true) or not.
  bool memo_decides_above(size_t id, double c, bool* above_c) const {
    return !memo_.empty() && memo_[id].decides_exclusion(c, above_c);
  }
  // (a) on cell id of g, next to the flood: V > c on it, from the memo when it decides.
  bool excluded(const CellGrid& g, size_t id, double c, CertifyProof& proof) {
    bool above_c = false;
    if (memo_decides_above(id, c, &above_c)) {
      if (above_c) proof.boxes += memo_[id].exclude_boxes;
      return above_c;
    }
    const long boxes = proof.boxes;
    double least = HUGE_VAL;
    above_c = above(g, id, c, proof, least);
    if (!memo_.empty()) memo_[id].record_exclusion(c, above_c, least, proof.boxes - boxes);
    return above_c;
  }

  static size_t cell_count(const CellGrid& g) {
    size_t total = 1;
    for (int k : g.n) total *= static_cast<size_t>(k);
    return total;
  }
  // The cell of g that holds the SEP (the origin).
  static size_t origin_cell(const CellGrid& g) {
    size_t id = 0;
    for (size_t d = 0; d < g.n.size(); ++d)
      id = id * static_cast<size_t>(g.n[d]) + static_cast<size_t>(std::floor(-g.min[d] / g.h[d]));
    return id;
  }
  // The face neighbours of cell id of g: per state, the next cell along it and the previous
  // one, in this order; −1 past the border.
  static std::vector<long> neighbours(const CellGrid& g, size_t id) {
    std::vector<long> out(2 * g.n.size());
    size_t stride = 1;
    for (size_t d = g.n.size(); d-- > 0;) {
      const int k = static_cast<int>(id / stride % static_cast<size_t>(g.n[d]));
      out[2 * d] = k + 1 < g.n[d] ? static_cast<long>(id + stride) : -1;
      out[2 * d + 1] = k > 0 ? static_cast<long>(id - stride) : -1;
      stride *= static_cast<size_t>(g.n[d]);
    }
    return out;
  }
  // Cell id of g as a box.
  Box cell(const CellGrid& g, size_t id) const {
    Box x;
    for (int d = n_ - 1; d >= 0; --d) {
      const size_t e = static_cast<size_t>(d);
      const int k = static_cast<int>(id % static_cast<size_t>(g.n[e]));
      id /= static_cast<size_t>(g.n[e]);
      x.rad[e] = 0.5 * g.h[e];
      x.mid[e] = g.min[e] + (k + 0.5) * g.h[e];
    }
    return x;
  }
  // The halves of box y along its longest side relative to box ref, lower half first.
  std::array<Box, 2> halves(const Box& y, const Box& ref) const {
    size_t d = 0;
    for (size_t e = 1; e < static_cast<size_t>(n_); ++e)
      if (y.rad[e] / ref.rad[e] > y.rad[d] / ref.rad[d]) d = e;
    std::array<Box, 2> h = {y, y};
    for (Box& half : h) {
      half.rad[d] *= 0.5;
      half.depth = y.depth + 1;
    }
    h[0].mid[d] = y.mid[d] - h[0].rad[d];
    h[1].mid[d] = y.mid[d] + h[1].rad[d];
    return h;
  }
  // Box x (or only its centre) lies in N.
  bool inside_local(const Box& x, bool centre_only = false) const {
    for (size_t d = 0; d < static_cast<size_t>(n_); ++d)
      if (std::abs(x.mid[d]) + (centre_only ? 0.0 : x.rad[d]) > local_.n[d]) return false;
    return true;
  }
  // A failing box x whose enclosure (of V̇ or V, per kind) is [lo, hi], not decided for `why`:
  // counted, and listed while fewer than options.max_failing are.
  void record(std::vector<CertifyBox>& failing, long& count, const Box& x, double lo, double hi,
              const char* kind, std::string why) const {
    ++count;
    if (static_cast<int>(failing.size()) >= o_.max_failing) return;
    CertifyBox b{{}, {}, lo, hi, kind, std::move(why)};
    for (size_t d = 0; d < static_cast<size_t>(n_); ++d) {
      b.centre.push_back(x.mid[d]);
      b.width.push_back(2 * x.rad[d]);
    }
    failing.push_back(std::move(b));
  }
  void record(std::vector<CertifyBox>& failing, long& count, const Box& x, const Ball& enclosure,
              const char* kind, std::string why) const {
    record(failing, count, x, enclosure.lower(), enclosure.upper(), kind, std::move(why));
  }
  // A leaf of the proof, listed with options.record_leaves.
  void leaf(std::vector<CertifyLeaf>& leaves, CertifyLeaf::Kind kind, const Box& x) const {
    if (!o_.record_leaves) return;
    leaves.push_back({kind, std::vector<double>(x.mid.begin(), x.mid.begin() + n_),
                      std::vector<double>(x.rad.begin(), x.rad.begin() + n_)});
  }

  const int n_;
  const CertifyOptions& o_;
  StopFlag stop_;
  LocalCertificate local_;        // (c), set by the prover's constructor
  std::optional<CellGrid> grid_;  // fixed by the first level whose flood closed
  std::vector<Memo> memo_;        // per cell of grid_ (none with CertifyOptions::record_leaves)
  std::vector<size_t> excluded_;  // the cells next to the last flood's B, proved V > c

 private:
  static constexpr std::array<double, 2> kGridMargins = {0.25, 1.0};  // of the extent, each side
  const int grid_cells_;
  const char* extent_of_;
  const CellGrid blank_cells_;
  const std::vector<std::array<double, 2>> blank_box_;
};

}  // namespace lyapkit::internal
