// certigeo::sdp — primal-dual interior-point solver for ConicProblem.
//
// Method: infeasible-start path following with Mehrotra's predictor-corrector, HKM direction on
// PSD blocks, Nesterov-Todd scaling on second-order cones, separate primal and dual step lengths
// computed exactly from block eigenvalues, ratio-test infeasibility detection, two tolerance
// tiers and stall detection.  Zero blocks (equalities on y) are handled through an augmented
// Schur system, so no variable splitting is needed.
//
// A Solver owns its workspaces: Setup() sizes them for one problem structure and Solve() reuses
// them without heap allocation inside the iteration loop.  Solving many problems with the same
// structure (as the branch and bound does) calls Setup() once per structure.
#pragma once

#include <memory>

#include "sdp/problem.h"
#include "sdp/settings.h"
#include "sdp/solution.h"

namespace certigeo::sdp {

class Solver {
 public:
  Solver();
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  /// Prepares workspaces for `problem` (which must stay alive until the next Setup()).  For a
  /// large problem (Settings::threads) this also starts the solver's helper threads, which live
  /// as long as the Solver: do not use it in a child process after fork().
  /// Returns false and explains in *why if the problem or settings are invalid.
  bool Setup(const ConicProblem& problem, const Settings& settings, std::string* why);
  /// Solves the problem given to Setup(); the certificate is computed by ComputeCertificate().
  Solution Solve();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: Setup() + Solve().  Invalid input gives Status::InvalidInput.
Solution Solve(const ConicProblem& problem, const Settings& settings = Settings());

}  // namespace certigeo::sdp
