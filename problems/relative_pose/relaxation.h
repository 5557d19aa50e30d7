// certigeo::relative_pose — the SDP big-M relaxation of the consensus problem in E (root node).
//
// Variables y = (E row-major (9), z_i (N)); minimize sum z_i subject to
//   |a_i . e| <= eps + M z_i,  0 <= z_i <= 1          a_i . e = f2_i' E f1_i  (two LP rows)
//   2 I4 + L(E) >= 0 and 2 I4 - L(E) >= 0             essential LMI (Prop. 5.8) for E and -E
//   [I3 E; E' I3] >= 0                                 ||E||_2 <= 1 (singular values 1, 1, 0)
//   normalization cell (j, k): E_jk >= sqrt(2)/3, |E_lm| <= E_jk for all (l, m)
// The normalization is what makes the relaxation meaningful: E = 0 satisfies every LMI (the
// convex hull of normalized essential matrices contains 0, since E and -E are both in it), and
// would make every match an inlier.  Every normalized essential matrix has ||E||_F^2 = 2, so
// its largest-magnitude entry is >= sqrt(2/9); flipping the sign of E (same criterion) makes it
// positive, so E lies in one of the nine cells, and max over cells of N - min sum z bounds the
// consensus of every true essential matrix.
//   per-point M (default): M_i = 1 - eps, tight (|f2' E f1| <= ||E||_2 <= 1, attained by some
//                          essential E for any bearing pair).
//   faithful:              the paper's single global constant M = sqrt(2) (from ||E||_F).
//   use_lmi = false:       no PSD blocks; ||E||_F <= sqrt(2) as a second-order cone instead
//                          (then M = sqrt(2) - eps).
#pragma once

#include <vector>

#include "problems/relative_pose/relative_pose.h"
#include "sdp/problem.h"

namespace certigeo::relative_pose {

struct RelaxationOptions {
  bool use_lmi = true;
  bool faithful = false;
};

/// The relaxation restricted to normalization cell `cell` = 3 j + k (0..8).
sdp::ConicProblem BuildRelaxation(const RelativePoseData& data, int cell,
                                  const RelaxationOptions& options);

struct RootBound {
  int upper_bound = 0;     ///< proven bound on the consensus (N when a cell failed)
  int sdp_solves = 0, sdp_failures = 0;
};

/// Solves the nine cells; a cell whose solve is not certified contributes N (never a guess).
RootBound SolveRootRelaxation(const RelativePoseData& data, const RelaxationOptions& options);

}  // namespace certigeo::relative_pose
