// certigeo::bench — seeded, deterministic generators of project-shaped SDPs.
//
// Every generator returns a normalized sdp::ConicProblem in the SDPA convention of
// sdp/problem.h (min c'y s.t. sum y_i A_i - A0 in K).  The same (arguments, seed) always give
// the same problem, bit for bit, on every platform (std::mt19937_64 plus our own
// uniform/normal transforms; std::*_distribution is not portable across standard libraries).
// Used by `certigeo bench sdp` (tools/cmd_bench.cc) and meant to be reused by tests.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "sdp/problem.h"

namespace certigeo::bench {

/// The linear map L of the SO(3) orbitope (Saunderson-Parrilo-Willsky, quaternion form):
/// conv SO(3) = { R : I4 + L(R) >= 0 }.  For a rotation R(q) from a unit quaternion q,
/// I4 + L(R) = 4 q q' (rank one, so the LMI is tight on SO(3)).
Eigen::Matrix4d OrbitopeMap(const Eigen::Matrix3d& R);

/// Self-check of OrbitopeMap: R = I and random rotations give min eig(I4 + L(R)) >= -1e-12,
/// and 1.1 * rotation gives a negative eigenvalue.  Returns false and explains in *why.
bool CheckOrbitopeMap(std::string* why);

/// (a) Consensus-style rotation + translation fit over the SO(3) orbitope.
/// Variables y = (r = vec(R) row-major R11,R12,..,R33 (9), t (3), s (1)): 13 in all.
/// Cones: one 4x4 PSD block I4 + L(R) >= 0, then N residual cones ||R u_i + t - v_i|| <= s,
/// as SecondOrder cones of dimension 4 (as_lmi = false) or as 4x4 PSD Schur-complement LMIs
/// [s I3, r_i; r_i', s] >= 0 (as_lmi = true).  Objective: minimize s.
/// Data: u_i uniform in [-1,1]^3, v_i = R_true u_i + t_true + 0.01 * normal noise.
sdp::ConicProblem MakeOrbitopeFit(int num_residuals, bool as_lmi, std::uint64_t seed);

/// (b), (c) Random bounded SDP in standard form with one n x n PSD block and m equalities:
///   max <A0, X> s.t. <A_k, X> = c_k (k = 1..m), X >= 0  (the dual (D) of sdp/problem.h).
/// A_1 = I (tr X = n); A_2.. each have `nnz_per` random upper-triangle entries, one of them at
/// a position private to that k (so the A_k are independent); c_k = <A_k, I>, so X0 = I is
/// strictly feasible; A0 is dense random symmetric.  Both (P) and (D) are strictly feasible.
/// Requires 1 <= m <= n (n + 1) / 2 and nnz_per >= 1.
sdp::ConicProblem MakeRandomStandardSdp(int n, int m, int nnz_per, std::uint64_t seed);

/// (b-dense) The same shape with dense coefficients: A_1 = I, A_2.. A_m dense random symmetric
/// (every upper-triangle entry standard normal), c_k = <A_k, I>, A0 dense random symmetric.
/// Both (P) and (D) are strictly feasible (X0 = I; y with a large first entry).
sdp::ConicProblem MakeDenseStandardSdp(int n, int m, std::uint64_t seed);

/// (d) The trivial SDP  min y s.t. y - 1 >= 0  (one 1x1 PSD block); optimum 1.
sdp::ConicProblem MakeTrivialSdp();

}  // namespace certigeo::bench
