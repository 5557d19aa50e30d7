// certigeo::triangulation (internal) — the four relaxations of the paper as QCQPs in scaled units.
//
// Monomial vectors (n views, base vector u, z the lifted vector):
//   T    z = (x_1..x_n, 1)                         d = 2n+1
//   RT   z = (y_1..y_n, theta_1..theta_n, 1)       d = 3n+1     (y_i = theta_i x_i)
//   TF   z = (x_1..x_n, 1) (x) Xbar                d = 8n+4     (Xbar in R^4, |Xbar| = 1)
//   RTF  z = (y, theta, 1) (x) Xbar                d = 12n+4
// Costs (times ScaledScene::weight): T/TF  sum |x_i - x~_i|^2;  RT/RTF  sum |y_i - theta_i x~_i|^2
// + (1 - theta_i) c_i, i.e. Eq. 12 with last column -c_i/2 (the confirmed slip), fractional
// ones as M (x) I4.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "problems/triangulation/geometry.h"
#include "problems/triangulation/qcqp.h"
#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation::internal {

/// `paper_form`: exactly the paper's constraint list (Table 1 counts, redundant rows included,
/// no facial reduction).  Otherwise the solved form: TF/RTF facially reduced (Z q_ik = 0),
/// moment constraints only for s <= t (BSym makes the others duplicates).
Qcqp BuildQcqp(const ScaledScene& s, Relaxation r, bool paper_form);

/// Whether the relaxation has the TLS binaries.
inline bool IsRobust(Relaxation r) { return r == Relaxation::RT || r == Relaxation::RTF; }
inline bool IsFractional(Relaxation r) { return r == Relaxation::TF || r == Relaxation::RTF; }

/// The lifted feasible point of (X, inliers): x_i = scaled projection of X, theta_i = 1 on
/// inliers (non-robust relaxations: every view), Xbar = (X; 1)/|(X; 1)|.
Eigen::VectorXd LiftPoint(const ScaledScene& s, Relaxation r, const Eigen::Vector3d& X,
                          const std::vector<int>& inliers);

/// Rounding (Sec. 5.3, with the eigenvector of the largest eigenvalue): a point and an inlier
/// set from a relaxed Z (d x d).  False when no finite point results.
bool RoundSolution(const ScaledScene& s, Relaxation r, const Eigen::MatrixXd& Z,
                   Eigen::Vector3d* X, std::vector<int>* inliers);

}  // namespace certigeo::triangulation::internal
