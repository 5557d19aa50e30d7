// certigeo::absolute_pose — the SDP relaxation of a branch-and-bound node (LMI form).
//
// Variables y = (R row-major (9), t (3), z_f for the free matches).  Minimize sum z_f s.t.
//   I4 + L(R) >= 0                       SO(3) orbitope (Eq. 24/25), unless use_lmi is false
//   -1 <= R_rc <= 1                      (valid on conv SO(3); keeps the no-LMI baseline bounded)
//   ||t + R c0|| <= r                    camera-centre ball (pose_geometry.h)
//   R0'R + R'R0 >= 2 cos(theta) I        rotation prior (Lemma 5.3), when given with theta < 180
//   0 <= z_f <= 1
//   per non-outlier match, q = R X_i + t:  ||A_i q|| <= eps q_3 + M_i z_i   (free; exact cone
//                                          without M for fixed inliers; Faithful: one global M)
//   pair cuts h'Rg >= c (pose_geometry.h): exact between fixed inliers, relaxed by
//   (1 + c) z for pairs with free matches.
// Every pose with C in the ball (and the prior, if any) under which the node's fixed inliers
// are inliers is feasible with z_i = 0 on its inliers and 1 elsewhere, so the optimum bounds the
// node's free outliers from below.  The cuts matter: the pixel cones are homogeneous in q, and
// conv SO(3) contains R = 0, so without them (R, t) = 0 satisfies every cone.
#pragma once

#include <vector>

#include "bnb/node.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/pose_geometry.h"
#include "problems/common/orbitope_map.h"
#include "sdp/problem.h"

namespace certigeo::absolute_pose {

struct RelaxationOptions {
  bool use_lmi = true;
  bool faithful = false;       ///< one global M for every match (the paper's big-M)
  bool use_pair_cuts = true;
  int max_fixed_pairs = 64;    ///< exact cuts between fixed inliers
  int anchors_per_free = 3;    ///< cuts between a free match and fixed inliers
  int partners_per_free = 2;   ///< cuts between two free matches
};

struct RelaxationLayout {
  int r_var = 0;               ///< R(r,c) is y[r_var + 3r + c]
  int t_var = 9;
  std::vector<int> z_var;      ///< per match: index of its z, or -1 when fixed
  /// A bound on |y|_inf over the whole feasible set (so on the optimum), for
  /// sdp::Settings::y_bound: it makes the solver's safe lower bound a proof.
  double y_bound = 0.0;
};

/// Adds L(R) of the orbitope (Eq. 24) for R(r,c) = y[first_var + 3r + c].
inline void AddRotationOrbitope(int block, int first_var, std::vector<sdp::SparseBlockMatrix>* A) {
  problems::AddOrbitopeMap(block, first_var, A);
}

sdp::ConicProblem BuildRelaxation(const AbsolutePoseData& data, const PoseGeometry& geo,
                                  const std::vector<bnb::Fix>& state,
                                  const RelaxationOptions& options, RelaxationLayout* layout);

}  // namespace certigeo::absolute_pose
