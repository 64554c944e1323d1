// What a certify level search knows of one cell of its fixed grid from earlier levels (issue 11,
// item 2), shared by the 2-state and the n-state provers. Internal to solvers/.
//
// Each fact is monotone in c. (a) V > c proved on the cell's pieces holds below their least lower
// bound; an exclusion that failed (a point with V ≤ c, or a piece at the depth limit) fails at
// every higher level. (b) A branch-and-bound tree whose leaves are all proved, local or discarded
// holds below its discarded boxes' least V bound; a failing box fails at every higher level. So a
// level the facts decide gets the answer a fresh proof would give.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace lyapkit::internal {

struct CellFacts {
  double excluded_below = -HUGE_VAL, included_from = HUGE_VAL;  // (a)
  double resolved_below = -HUGE_VAL, failed_from = HUGE_VAL;    // (b)
  long exclude_boxes = 0;  // the boxes of the exclusion that held

  // Whether the facts decide (a) at c; *above: V > c on the cell.
  bool decides_exclusion(double c, bool* above) const {
    *above = c < excluded_below;
    return *above || c >= included_from;
  }
  // (a) at c held (`least`: its pieces' least lower bound of V; `boxes`: what it took) or not.
  void record_exclusion(double c, bool above, double least, long boxes) {
    if (above) {
      excluded_below = least;
      exclude_boxes = boxes;
    } else {
      included_from = std::min(included_from, c);
    }
  }
  // Whether the facts decide (b) at c; *failed: a box fails there (else the tree resolves).
  bool decides_tree(double c, bool* failed) const {
    *failed = !(c < resolved_below) && c >= failed_from;
    return c < resolved_below || *failed;
  }
  // (b) at c failed, or resolved with `min_discard` the least V bound of its discarded boxes.
  void record_tree(double c, bool failed, double min_discard) {
    if (failed)
      failed_from = std::min(failed_from, c);
    else
      resolved_below = min_discard;
  }
};

// After a proof at `level` certified with B's cells `in` (in[id] = 1) and the cells next to B
// `excluded`: the level below which the same B and the same trees prove R too (the least
// resolved_below of B's cells and excluded_below of its neighbours), at least `level`.
template <class Memo>
double valid_below(double level, const std::vector<char>& in, const std::vector<size_t>& excluded,
                   const std::vector<Memo>& memo) {
  double up = HUGE_VAL;
  for (size_t id = 0; id < in.size(); ++id)
    if (in[id]) up = std::min(up, memo[id].resolved_below);
  for (size_t id : excluded) up = std::min(up, memo[id].excluded_below);
  return std::max(up, level);
}

}  // namespace lyapkit::internal
