// The interior-point loop: initial point, Mehrotra predictor-corrector, step control,
// termination tiers, infeasibility ratio tests and the best-iterate fallback.
#include "sdp/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "sdp/certificate.h"
#include "sdp/compiled_problem.h"
#include "sdp/dense_la.h"
#include "sdp/extended_precision.h"
#include "sdp/ipm_state.h"
#include "sdp/presolve.h"
#include "sdp/schur.h"
#include "sdp/thread_team.h"

namespace certigeo::sdp {

using internal::CompiledProblem;
using internal::IpmState;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNoRay = std::numeric_limits<double>::infinity();
// PSD blocks from this order start the thread team (see Prepare()): one product of two such
// blocks is ~50 Mflop, ~2 ms of one core, against ~0.05 ms to wake the helpers.
constexpr int kTeamBlockMinDim = 300;
constexpr double kCenteringGap = 0.9;  // the residual-stall centering applies below this gap

// Step and centering rules of one run.  A run that ends in numerical_error is restarted from
// the initial point with the next, more conservative strategy; the first to end otherwise is
// returned.  The ill-posed SDPLIB hinf problems end near the reduced tier with the X step
// collapsing, at an iterate that depends on round-off: a shorter step cap (less of the distance
// to the boundary) or stronger centering while the residual stalls reaches the tier on some of
// them where the default does not (docs/sdp.md).  Runs that end in any other status are final.
struct Strategy {
  double max_step_fraction;     // cap on the fraction of the distance to the boundary
  double infeasible_centering;  // sigma >= this * (relative infeasibility) / (relative mu)
};
constexpr Strategy kStrategies[] = {{0.995, 0.1}, {0.9, 0.1}, {0.995, 0.3}};
constexpr int kNumStrategies = static_cast<int>(sizeof(kStrategies) / sizeof(kStrategies[0]));
// Lanczos step lengths (sdp/lanczos.h) are proven for steps of at most this fraction.
constexpr bool StepFractionsProvenByLanczos() {
  for (const Strategy& st : kStrategies) {
    if (st.max_step_fraction > internal::kLanczosMaxStepFraction) return false;
  }
  return true;
}
static_assert(StepFractionsProvenByLanczos(),
              "a strategy takes a larger fraction than the Lanczos proof covers");
constexpr int kRecentIterates = 6;     // iterates kept as upper-bound candidates

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double FroNorm(const CompiledProblem& cp, const BlockMatrix& B) {
  double s = 0.0;
  for (size_t k = 0; k < cp.blocks.size(); ++k) s += B.blocks[k].squaredNorm();
  return std::sqrt(s);
}

// Measures of the current iterate used for termination, all relative.
struct Measures {
  double pobj = 0.0, dobj = 0.0, gap_rel = 0.0, pinf = 0.0, dinf = 0.0;
  double merit() const { return std::max({gap_rel, pinf, dinf}); }
  /// Distance to the reduced tier: below 1 means the iterate meets it.  Used to pick the
  /// best iterate, so the fallback keeps the one that satisfies the tier when one does.
  double tier_merit(const Settings& st) const {
    const double tg = std::max(st.reduced_tol_gap_rel, 1e-300);
    const double tf = std::max(st.reduced_tol_feas, 1e-300);
    return std::max({gap_rel / tg, pinf / tf, dinf / tf});
  }
};

}  // namespace

struct Solver::Impl {
  const ConicProblem* problem = nullptr;
  // Presolve: when some constraints are consistent combinations of others, the loop runs on
  // `reduced` (variables `keep` only) and y is expanded with zeros on return.
  ConicProblem reduced;
  std::vector<int> keep;
  bool presolved = false;
  Settings settings;
  CompiledProblem cp;
  IpmState s;
  std::unique_ptr<internal::ThreadTeam> team;  // see Prepare()
  // Best iterate seen, restored when the solve ends without meeting a tier.
  Eigen::VectorXd best_y;
  BlockMatrix best_X, best_Z;
  BlockMatrix neg_a0;   // -A0 (dense), built once in Setup() for the dual ray test
  // The last kRecentIterates values of y (a ring, columns): candidates for the safe upper
  // bound when the final y is on the boundary of K within rounding (ComputeCertificate).
  Eigen::MatrixXd recent_y;
  int recent_count = 0, recent_next = 0;
  void RememberY();
  // The iterate with the lowest c'y among those whose Z residual meets tol_feas, over every run
  // of one Solve(): a stalled solve (SDPLIB hinf13) passes points with a lower objective than
  // the one it returns, and such a point, once certified, is the better safe upper bound.
  Eigen::VectorXd lowest_y;
  double lowest_obj = std::numeric_limits<double>::infinity();
  void RememberLowest(const Measures& me);
  std::vector<Eigen::VectorXd> RecentYNewestFirst() const;  // in the full problem's variables
  Eigen::VectorXd ToFullVariables(const Eigen::VectorXd& y) const;  // zeros where presolved out

  void Prepare();  // compiles the (reduced or full) problem and sizes the workspaces
  void InitialPoint();
  Measures Measure();
  bool PrimalInfeasibleRay(const Measures& me, double* residual);
  bool DualInfeasibleRay(const Measures& me, double* residual);
  Solution Run(const Strategy& strategy, double time_limit_s);
  Solution RunWithRestarts();
  // After a numerical_error: the extended-precision re-solve, adopted when certified.
  void ResolveInExtendedPrecision(Solution* sol);
};

void Solver::Impl::InitialPoint() {
  // SDPT3-style scaled identities: large enough that the start is well centred for the data.
  s.y.setZero();
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    const double n = block.cone.dim;
    double max_ratio = 0.0;
    double max_norm = block.a0_norm;
    for (const auto& coef : block.coefs) {
      max_ratio = std::max(max_ratio, (1.0 + std::abs(cp.c[coef.var])) / (1.0 + coef.norm_fro));
      max_norm = std::max(max_norm, coef.norm_fro);
    }
    const double root = std::sqrt(n);
    const double xi = std::max({10.0, root, n * max_ratio});
    const double eta = std::max({10.0, root, max_norm});
    Eigen::MatrixXd& X = s.X.blocks[k];
    Eigen::MatrixXd& Z = s.Z.blocks[k];
    X.setZero();
    Z.setZero();
    switch (block.cone.kind) {
      case ConeKind::PSD:
        X.diagonal().setConstant(xi);
        Z.diagonal().setConstant(eta);
        break;
      case ConeKind::Nonnegative:
        X.setConstant(xi);
        Z.setConstant(eta);
        break;
      case ConeKind::SecondOrder:
        X(0, 0) = xi;
        Z(0, 0) = eta;
        break;
      case ConeKind::Zero: break;
    }
  }
}

Measures Solver::Impl::Measure() {
  // Rz = A'y - A0 - Z (Z is zero on Zero blocks), rb = c - A(X).
  internal::ApplyAdjoint(cp, s.y, &s.Rz);
  for (size_t k = 0; k < cp.blocks.size(); ++k) s.Rz.blocks[k] -= s.Z.blocks[k];
  internal::ApplyForward(cp, s.X, &s.rb);
  s.rb = cp.c - s.rb;
  Measures me;
  me.pobj = cp.c.dot(s.y);
  s.tmp_m.setZero();
  // <A0, X> = <A'y - Z - Rz, X> would compound errors; evaluate it from the data instead.
  double dobj = 0.0;
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    const auto& block = cp.blocks[k];
    const Eigen::MatrixXd& X = s.X.blocks[k];
    const bool psd = block.cone.kind == ConeKind::PSD;
    for (const auto& e : block.a0) {
      dobj += psd ? (e.row == e.col ? e.value * X(e.row, e.row) : 2.0 * e.value * X(e.row, e.col))
                  : e.value * X(e.row, 0);
    }
  }
  me.dobj = dobj;
  me.gap_rel = std::abs(me.pobj - me.dobj) / (1.0 + std::abs(me.pobj) + std::abs(me.dobj));
  me.pinf = FroNorm(cp, s.Rz) / (1.0 + cp.a0_norm);
  me.dinf = s.rb.norm() / (1.0 + cp.c_norm);
  return me;
}

bool Solver::Impl::PrimalInfeasibleRay(const Measures& me, double* residual) {
  // (P) infeasible: X in K with A(X) = 0 and <A0, X> > 0.  Normalize the iterate by <A0, X>.
  if (!(me.dobj > 0.0)) return false;
  internal::ApplyForward(cp, s.X, &s.tmp_m);
  *residual = s.tmp_m.norm() / me.dobj;
  return *residual < settings.tol_infeas && FroNorm(cp, s.X) > 1e2;
}

bool Solver::Impl::DualInfeasibleRay(const Measures& me, double* residual) {
  // (D) infeasible: y with A'(y) in K and c'y < 0.  A'(y) = Z + A0 + Rz; the ray residual is the
  // part of A'(y)/(-c'y) that is not the cone element Z/(-c'y).
  if (!(me.pobj < 0.0)) return false;
  double sq = 0.0;
  for (size_t k = 0; k < cp.blocks.size(); ++k) {
    sq += (s.Rz.blocks[k] - neg_a0.blocks[k]).squaredNorm();
  }
  *residual = std::sqrt(sq) / (-me.pobj);
  return *residual < settings.tol_infeas && s.y.norm() > 1e2;
}

Solution Solver::Impl::Run(const Strategy& strategy, double time_limit_s) {
  const auto start = Clock::now();
  Solution sol;
  InitialPoint();
  best_y = s.y;
  best_X = s.X;
  best_Z = s.Z;
  double best_merit = std::numeric_limits<double>::infinity();
  double best_gap = best_merit, best_pinf = best_merit, best_dinf = best_merit;
  double best_ray = best_merit, best_mu = best_merit;
  int since_best = 0;
  Status status = Status::MaxIterations;
  std::string message = "iteration limit reached";
  double gamma = settings.step_fraction;
  double last_step_x = 0.0, last_step_z = 0.0, last_sigma = 0.0;
  double last_infeasibility = std::numeric_limits<double>::infinity();
  int it = 0;
  recent_count = recent_next = 0;
  for (; it <= settings.max_iter; ++it) {
    const Measures me = Measure();
    RememberY();
    RememberLowest(me);
    if (settings.verbose) {
      std::fprintf(stderr,
                   "%3d  pobj % .9e  dobj % .9e  gap %.2e  pinf %.2e  dinf %.2e  mu %.2e  "
                   "step %.2f %.2f  sigma %.2f  |X| %.1e |y| %.1e\n",
                   it, me.pobj, me.dobj, me.gap_rel, me.pinf, me.dinf,
                   internal::Complementarity(cp, s.X, s.Z) / std::max(1, cp.degree), last_step_x,
                   last_step_z, last_sigma, FroNorm(cp, s.X), s.y.norm());
    }
    if (!std::isfinite(me.merit())) {
      status = Status::NumericalError;
      message = "non-finite iterate";
      break;
    }
    // Progress = any of gap, primal or dual infeasibility improving by 10% on its best so
    // far; degenerate problems converge slowly but keep improving one of them.
    // An infeasible problem makes progress by growing a ray: count its residual too.
    double ray_p = kNoRay, ray_d = kNoRay;
    const bool primal_ray = PrimalInfeasibleRay(me, &ray_p);
    const bool dual_ray = DualInfeasibleRay(me, &ray_d);
    // The reference values move only when progress is declared, so a slow but steady
    // decrease (a few percent per iteration) still counts.  While both residuals are met and
    // the relative gap is still large, halving mu counts as well: with the objectives
    // crossing zero from opposite sides the relative gap stays near 1 for many iterations
    // while mu falls steadily (seen on RTF triangulation relaxations).  Not near the end,
    // where a falling mu with a stuck gap is the stall the test is for.
    const double mu_now = internal::Complementarity(cp, s.X, s.Z) / std::max(1, cp.degree);
    const bool mu_progress = me.gap_rel > 0.1 && me.pinf < settings.tol_feas &&
                             me.dinf < settings.tol_feas && mu_now < 0.5 * best_mu;
    const bool progress = me.gap_rel < 0.9 * best_gap || me.pinf < 0.9 * best_pinf ||
                          me.dinf < 0.9 * best_dinf || ray_p < 0.9 * best_ray ||
                          ray_d < 0.9 * best_ray || mu_progress;
    since_best = progress ? 0 : since_best + 1;
    if (progress) {
      best_ray = std::min({best_ray, ray_p, ray_d});
      best_gap = std::min(best_gap, me.gap_rel);
      best_pinf = std::min(best_pinf, me.pinf);
      best_dinf = std::min(best_dinf, me.dinf);
      best_mu = std::min(best_mu, mu_now);
    }
    if (me.tier_merit(settings) < best_merit) {
      best_merit = me.tier_merit(settings);
      best_y = s.y;
      best_X = s.X;
      best_Z = s.Z;
    }
    if (me.gap_rel < settings.tol_gap_rel && me.pinf < settings.tol_feas &&
        me.dinf < settings.tol_feas) {
      status = Status::Solved;
      message = "converged";
      break;
    }
    if (primal_ray) {
      status = Status::PrimalInfeasible;
      message = "primal infeasible (SDPA sense): ray X found";
      break;
    }
    if (dual_ray) {
      status = Status::DualInfeasible;
      message = "dual infeasible (SDPA sense): ray y found";
      break;
    }
    if (it == settings.max_iter) break;
    if (time_limit_s > 0.0 && Seconds(start) > time_limit_s) {
      status = Status::MaxTime;
      message = "time limit reached";
      break;
    }
    if (since_best >= settings.stall_iters) {
      status = Status::NumericalError;
      message = "no progress";
      break;
    }
    if (FroNorm(cp, s.X) > settings.divergence || s.y.norm() > settings.divergence) {
      status = Status::NumericalError;
      message = "iterates diverged without an infeasibility certificate";
      break;
    }
    // A miss r in A(dX) = rb costs about |y| |r| in the gap and |r| in the residual; below a
    // tenth of either tolerance the long double fallback of the Newton solve cannot help.
    s.ld_floor = 0.1 * std::min(settings.tol_feas * (1.0 + cp.c_norm),
                                settings.tol_gap_rel * (1.0 + std::abs(me.pobj) + std::abs(me.dobj)) /
                                    std::max(1.0, s.y.norm()));
    if (!internal::FactorNewtonSystem(cp, &s)) {
      status = Status::NumericalError;
      message = "Schur complement not positive definite";
      break;
    }
    // Predictor (affine scaling).
    const double mu = internal::Complementarity(cp, s.X, s.Z) / std::max(1, cp.degree);
    internal::FormComplementarityRhs(cp, &s, 0.0, false);
    internal::SolveNewton(cp, &s, &s.dy_aff, &s.dX_aff, &s.dZ_aff);
    double ax = 0.0, az = 0.0;
    internal::MaxSteps(cp, &s, s.dX_aff, s.dZ_aff, /*cap=*/1.0, &ax, &az);  // used as min(1, .)
    ax = std::min(1.0, ax);
    az = std::min(1.0, az);
    double mu_aff = 0.0;
    for (size_t k = 0; k < cp.blocks.size(); ++k) {
      if (cp.blocks[k].cone.kind == ConeKind::Zero) continue;
      mu_aff += (s.X.blocks[k] + ax * s.dX_aff.blocks[k])
                    .cwiseProduct(s.Z.blocks[k] + az * s.dZ_aff.blocks[k])
                    .sum();
    }
    mu_aff /= std::max(1, cp.degree);
    const double expon = std::max(1.0, 3.0 * std::min(ax, az) * std::min(ax, az));
    double sigma = std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), expon);
    if (cp.degree == 0) sigma = 0.0;
    // Keep mu from running ahead of a stalling infeasibility: once the relative complementarity
    // is below kInfeasibleCentering times the residual, the residual can no longer be removed
    // before the iterates reach the boundary (SDPLIB hinf: mu fell 100x per iteration while the
    // equality residual stayed put, and the X step then collapsed).  Only while the residual
    // falls less than 10x per iteration: with full steps it falls as fast as mu and needs no
    // help (an unconditional floor cost orbsoc 1-2 extra iterations in the infeasible start).
    // And not in the infeasible start, while the relative gap is still ~1: there the residual
    // is large against mu by construction, and the floor forced pure centering steps (RTF
    // relaxations: 1-3 more iterations).  The constants are set on SDPLIB hinf, whose outcome
    // is sensitive to them (0.1 or 0.6 instead of 0.9 turns hinf5 or hinf11 into
    // numerical_error); see docs/sdp.md.
    const double mu_rel = mu * cp.degree / (1.0 + std::abs(me.pobj) + std::abs(me.dobj));
    const double infeasibility = std::max(me.pinf, me.dinf);
    if (mu_rel > 0.0 && it > 0 && me.gap_rel < kCenteringGap &&
        infeasibility > settings.tol_feas && infeasibility > 0.1 * last_infeasibility) {
      sigma = std::max(sigma,
                       std::min(1.0, strategy.infeasible_centering * infeasibility / mu_rel));
    }
    last_infeasibility = infeasibility;
    // Corrector.
    internal::FormComplementarityRhs(cp, &s, sigma * mu, true);
    internal::SolveNewton(cp, &s, &s.dy, &s.dX, &s.dZ);
    // gamma >= 0.9 below, so a step of 1 / 0.9 already gives min(1, gamma * step) = 1, and
    // gamma itself is the same (the strategy's cap) whether the true step is 1 / 0.9 or larger.
    internal::MaxSteps(cp, &s, s.dX, s.dZ, /*cap=*/1.0 / 0.9, &ax, &az);
    gamma = std::max(settings.step_fraction, 0.9 + 0.09 * std::min(ax, az));
    gamma = std::min(gamma, strategy.max_step_fraction);
    double step_x = std::min(1.0, gamma * ax);
    const double step_z = std::min(1.0, gamma * az);
    // In exact arithmetic c - A(X + a dX) = (1 - a) rb.  When round-off in the Newton solve
    // makes A(dX) miss rb by more than rb itself, a long step corrupts X's equality residual
    // (and with it the gap); shorten the X step until the residual at most doubles.
    {
      internal::ApplyForward(cp, s.dX, &s.tmp_m);      // A(dX)
      const double floor = 0.5 * settings.tol_feas * (1.0 + cp.c_norm);
      const double limit = std::max(2.0 * s.rb.norm(), floor);
      for (int halve = 0; halve < 6; ++halve) {
        s.r1 = s.rb - step_x * s.tmp_m;
        if (s.r1.norm() <= limit) break;
        step_x *= 0.5;
      }
    }
    for (size_t k = 0; k < cp.blocks.size(); ++k) {
      s.X.blocks[k] += step_x * s.dX.blocks[k];
      s.Z.blocks[k] += step_z * s.dZ.blocks[k];
    }
    s.y += step_z * s.dy;
    last_step_x = step_x;
    last_step_z = step_z;
    last_sigma = sigma;
    if (std::max(step_x, step_z) < 1e-10) {
      status = Status::NumericalError;
      message = "step length collapsed";
      ++it;
      break;
    }
  }
  sol.iterations = std::min(it, settings.max_iter);
  const bool infeasible =
      status == Status::PrimalInfeasible || status == Status::DualInfeasible;
  if (status != Status::Solved && !infeasible) {
    // Fall back to the best iterate; it may meet the reduced tier.
    s.y = best_y;
    s.X = best_X;
    s.Z = best_Z;
    const Measures me = Measure();
    if (me.gap_rel < settings.reduced_tol_gap_rel && me.pinf < settings.reduced_tol_feas &&
        me.dinf < settings.reduced_tol_feas) {
      message = "reduced tolerances met (" + message + ")";
      status = Status::AlmostSolved;
    }
  }
  sol.status = status;
  sol.message = message;
  if (presolved) {
    sol.message += " (presolve: " + std::to_string(problem->num_vars() - cp.m) +
                   " dependent constraints removed)";
  }
  const std::vector<Eigen::VectorXd> upper_candidates = RecentYNewestFirst();
  auto export_point = [&] {
    sol.y = ToFullVariables(s.y);
    sol.X = s.X;
    sol.Z = s.Z;
    // The lowest iterate only after a stall (numerical_error, or almost_solved: the fallback to
    // the best-merit iterate once the loop stopped improving), where the returned point can lie
    // far above it (hinf13: 45.57 against 44.86); the certificate tries it only below the bound
    // it proved otherwise.  Not after a limit: the certificate of a solve stopped at max_iter
    // then costs the same at every limit, which the allocation test relies on.
    const bool stalled = status == Status::NumericalError || status == Status::AlmostSolved;
    const bool lower = stalled && lowest_obj < cp.c.dot(s.y);
    const Eigen::VectorXd lowest_full = lower ? ToFullVariables(lowest_y) : Eigen::VectorXd();
    sol.cert = ComputeCertificate(*problem, sol.y, sol.X, settings.y_bound, &upper_candidates,
                                  lower ? &lowest_full : nullptr);
  };
  export_point();
  if (status == Status::Solved && sol.iterations > 0 &&
      (sol.cert.min_eig_X < 0.0 || sol.cert.min_eig_Z < 0.0)) {
    // The last step ended within round-off of the cone's boundary (smallest eigenvalues of the
    // order of eps |X|, seen on SDPLIB hinf9): take a shorter last step, which moves the point
    // back inside, if the shorter step still meets the tolerances.
    const BlockMatrix X_end = s.X, Z_end = s.Z;
    const Eigen::VectorXd y_end = s.y;
    const bool z_was_inside = sol.cert.min_eig_Z >= 0.0;
    bool inside = false;
    for (const double theta : {0.01, 0.1, 0.5}) {
      for (size_t k = 0; k < cp.blocks.size(); ++k) {
        s.X.blocks[k] = X_end.blocks[k] - (theta * last_step_x) * s.dX.blocks[k];
        s.Z.blocks[k] = Z_end.blocks[k] - (theta * last_step_z) * s.dZ.blocks[k];
      }
      s.y = y_end - (theta * last_step_z) * s.dy;
      const Measures me = Measure();
      if (!(me.gap_rel < settings.tol_gap_rel && me.pinf < settings.tol_feas &&
            me.dinf < settings.tol_feas)) {
        continue;
      }
      export_point();
      // Z = A'y - A0 may be outside by the dual residual itself, which no step length fixes:
      // then only X is asked to move inside.
      if (sol.cert.min_eig_X >= 0.0 && (sol.cert.min_eig_Z >= 0.0 || !z_was_inside)) {
        inside = true;
        break;
      }
    }
    if (!inside) {
      s.X = X_end;
      s.Z = Z_end;
      s.y = y_end;
      export_point();
    }
  }
  sol.time.solve_s = Seconds(start);
  if (infeasible) {
    sol.cert.ray_residual = RayResidual(*problem, sol);
    // An infeasibility status (its ray passed the solver's test) withdraws the bound it
    // contradicts: with (P) unbounded below (dual ray) no lower bound, with (P) infeasible
    // (primal ray) no upper bound and no witness, whatever the last iterate's numbers suggest.
    const double inf = std::numeric_limits<double>::infinity();
    if (status == Status::DualInfeasible) sol.cert.safe_lower_bound = -inf;
    if (status == Status::PrimalInfeasible) {
      sol.cert.safe_upper_bound = inf;
      sol.cert.upper_bound_y.resize(0);
      sol.cert.infeasibility_proven =
          ProvesPrimalInfeasibleInBox(*problem, sol.X, settings.y_bound);
    }
  }
  return sol;
}

namespace {
std::string Restarts(int k) { return std::to_string(k) + (k == 1 ? " restart" : " restarts"); }

// Every run's safe upper bound is proven by its own witness, so the lower of two runs' bounds
// holds for the solve.  Not into an infeasibility answer: after a primal ray there is no upper
// bound, after a dual ray the optimum is -infinity.
void KeepLowerUpperBound(const Certificate& from, Solution* to) {
  if (to->status == Status::PrimalInfeasible || to->status == Status::DualInfeasible) return;
  if (!(from.safe_upper_bound < to->cert.safe_upper_bound)) return;
  to->cert.safe_upper_bound = from.safe_upper_bound;
  to->cert.upper_bound_y = from.upper_bound_y;
  to->cert.upper_bound_blend = from.upper_bound_blend;
}
}  // namespace

Solution Solver::Impl::RunWithRestarts() {
  const auto start = Clock::now();
  lowest_obj = std::numeric_limits<double>::infinity();
  Solution first = Run(kStrategies[0], settings.time_limit_s);
  if (first.status != Status::NumericalError) return first;
  int iterations = first.iterations;
  int restarts = 0;
  for (int k = 1; k < kNumStrategies; ++k) {
    double limit = settings.time_limit_s;
    if (limit > 0.0) {
      limit -= Seconds(start);
      if (limit <= 0.0) break;  // the time limit covers all runs
    }
    Solution sol = Run(kStrategies[k], limit);
    iterations += sol.iterations;
    restarts = k;
    if (sol.status == Status::NumericalError) {
      KeepLowerUpperBound(sol.cert, &first);  // first holds the lowest bound of the runs so far
      continue;
    }
    KeepLowerUpperBound(first.cert, &sol);
    sol.iterations = iterations;
    sol.restarts = restarts;
    sol.time.solve_s = Seconds(start);
    sol.message += " (after " + Restarts(k) + " with a more conservative strategy)";
    return sol;
  }
  // None helped: the first run's result, which the other strategies did not improve on.
  first.iterations = iterations;
  first.restarts = restarts;
  first.time.solve_s = Seconds(start);
  if (restarts > 0) first.message += " (" + Restarts(restarts) + " did not help)";
  return first;
}

Solver::Solver() : impl_(std::make_unique<Impl>()) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

bool Solver::Setup(const ConicProblem& problem, const Settings& settings, std::string* why) {
  const auto start = Clock::now();
  if (!settings.Validate(why) || !problem.Validate(why)) return false;
  internal::ConfigureBlasThreads();
  impl_->problem = &problem;
  impl_->settings = settings;
  impl_->presolved = internal::FindIndependentConstraints(problem, &impl_->keep);
  if (impl_->presolved) impl_->reduced = internal::RestrictVariables(problem, impl_->keep);
  impl_->Prepare();
  (void)Seconds(start);
  return true;
}

void Solver::Impl::RememberY() {
  recent_y.col(recent_next) = s.y;
  recent_next = (recent_next + 1) % kRecentIterates;
  recent_count = std::min(recent_count + 1, kRecentIterates);
}

void Solver::Impl::RememberLowest(const Measures& me) {
  if (!(me.pinf <= settings.tol_feas) || !(me.pobj < lowest_obj)) return;
  lowest_obj = me.pobj;
  lowest_y = s.y;
}

Eigen::VectorXd Solver::Impl::ToFullVariables(const Eigen::VectorXd& y) const {
  if (!presolved || y.size() == 0) return y;
  Eigen::VectorXd full = Eigen::VectorXd::Zero(problem->num_vars());
  for (size_t i = 0; i < keep.size(); ++i) full[keep[i]] = y[static_cast<Eigen::Index>(i)];
  return full;
}

std::vector<Eigen::VectorXd> Solver::Impl::RecentYNewestFirst() const {
  std::vector<Eigen::VectorXd> out;
  for (int j = 1; j <= recent_count; ++j) {
    out.push_back(
        ToFullVariables(recent_y.col((recent_next - j + kRecentIterates) % kRecentIterates)));
  }
  return out;
}

void Solver::Impl::Prepare() {
  cp = internal::Compile(presolved ? reduced : *problem);
  // Helper threads only where kernels are large enough to split: a Schur system of order
  // kParallelCholeskyMinDim (internal::CholeskyUpper, the assembly in FactorNewtonSystem) or a
  // PSD block of order kTeamBlockMinDim (its dense products, internal::Gemm).  Started here,
  // outside the iteration loop, and kept across Solve() calls of the same Setup().
  int max_psd = 0;
  for (const auto& b : cp.blocks) {
    if (b.cone.kind == ConeKind::PSD) max_psd = std::max(max_psd, b.cone.dim);
  }
  const bool large = cp.m >= internal::kParallelCholeskyMinDim || max_psd >= kTeamBlockMinDim;
  const int threads = large ? internal::ResolveThreads(settings.threads) : 1;
  if (threads <= 1) {
    team.reset();
  } else if (!team || team->size() != threads) {
    team = std::make_unique<internal::ThreadTeam>(threads);
  }
  s.team = team.get();
  s.Allocate(cp);
  recent_y = Eigen::MatrixXd::Zero(cp.m, kRecentIterates);
  lowest_y = Eigen::VectorXd::Zero(cp.m);  // sized here: the copies in the loop allocate nothing
  neg_a0 = s.T;  // block shapes; s.y is zero after Allocate()
  internal::ApplyAdjoint(cp, s.y, &neg_a0);
}

Solution Solver::Solve() {
  if (!impl_->problem) {
    Solution sol;
    sol.status = Status::InvalidInput;
    sol.message = "Solve() called before a successful Setup()";
    return sol;
  }
  const internal::ScopedGemmTeam gemm_team(impl_->team.get());
  Solution sol = impl_->RunWithRestarts();
  if (impl_->presolved && IsOptimal(sol.status)) {
    // The dropped constraints are met only as well as the presolve's dependence test allows
    // (nearly dependent ones pass it): if the full problem's residual misses the tier, solve
    // the full problem instead.
    const bool solved = sol.status == Status::Solved;
    const double tf = solved ? impl_->settings.tol_feas : impl_->settings.reduced_tol_feas;
    if (!(sol.cert.res_dual <= tf)) {
      impl_->presolved = false;
      impl_->Prepare();
      const double first_s = sol.time.solve_s;
      sol = impl_->RunWithRestarts();
      sol.time.solve_s += first_s;
      sol.message += " (presolve undone: the removed constraints missed the tolerance)";
      impl_->presolved = true;  // the next Solve() of this Setup() starts the same way
      impl_->Prepare();
    }
  }
  if (sol.status == Status::NumericalError && impl_->settings.extended_precision) {
    impl_->ResolveInExtendedPrecision(&sol);
  }
  return sol;
}

void Solver::Impl::ResolveInExtendedPrecision(Solution* sol) {
  const auto start = Clock::now();
  const ConicProblem& solved = presolved ? reduced : *problem;
  std::string why_not;
  if (!internal::ExtendedPrecisionApplies(solved, &why_not)) {
    sol->message += " (no extended-precision re-solve: " + why_not + ")";
    return;
  }
  double limit = settings.time_limit_s;
  if (limit > 0.0) {
    limit -= sol->time.solve_s;
    if (limit <= 0.0) return;
  }
  const internal::ExtendedPrecisionResult r =
      internal::SolveExtendedPrecision(solved, settings, limit);
  sol->iterations += r.iterations;

  // Each point is judged in double, from the data alone, like the main solve's.  The best
  // tier wins, then the smallest certified max(gap, residuals), as in the main solve.  Every
  // point's proven upper bound counts: an earlier iterate lies further inside the cone, so its
  // bound survives the rounding of Z(y) better (hinf13's y grows to ~3e8).
  Solution best;
  double best_merit = std::numeric_limits<double>::infinity();
  const internal::ExtendedPrecisionPoint* best_point = nullptr;
  for (const internal::ExtendedPrecisionPoint& point : r.points) {
    Solution ext;
    ext.y = ToFullVariables(point.y);
    ext.X = point.X;
    std::vector<Eigen::VectorXd> candidates;  // earlier iterates, newest first
    for (const int back : {1, 2, 3, 4, 6, 8, 12, 16, 24, 32}) {
      if (point.iteration - back < 0) break;
      candidates.push_back(ToFullVariables(r.history_y[static_cast<size_t>(point.iteration - back)]));
    }
    ext.cert = ComputeCertificate(*problem, ext.y, ext.X, settings.y_bound, &candidates);
    KeepLowerUpperBound(ext.cert, sol);  // every proven upper bound holds, whatever the tier
    for (const Status tier : {Status::Solved, Status::AlmostSolved}) {
      ext.status = tier;
      std::string why;
      if (!VerifyCertificate(*problem, ext, settings, &why)) continue;
      const double merit =
          std::max({ext.cert.gap_rel, ext.cert.res_primal, ext.cert.res_dual});
      const bool better_tier =
          best_point == nullptr || (tier == Status::Solved && best.status != Status::Solved);
      const bool same_tier = best_point != nullptr && tier == best.status;
      if (better_tier || (same_tier && merit < best_merit)) {
        best = ext;
        best_merit = merit;
        best_point = &point;
      }
      break;
    }
  }
  sol->time.solve_s += Seconds(start);
  if (best_point == nullptr) {
    char measures[160];
    const double g = r.points.empty() ? std::nan("") : r.points[0].gap_rel;
    std::snprintf(measures, sizeof(measures), "a gap of %.1e after %d iterations", g, r.iterations);
    sol->message += std::string(" (the extended-precision re-solve reached ") + measures +
                    ", and no tier certified: " + r.stop_reason + ")";
    return;
  }
  best.Z = LmiSlack(*problem, best.y);
  best.iterations = sol->iterations;
  best.restarts = sol->restarts;
  best.time = sol->time;
  best.extended_precision = true;
  char measures[200];
  std::snprintf(measures, sizeof(measures), "iterate %d of %d, gap %.1e, residuals %.1e and %.1e",
                best_point->iteration, r.iterations, best.cert.gap_rel, best.cert.res_primal,
                best.cert.res_dual);
  best.message = std::string(ToString(best.status)) + " by the extended-precision re-solve (" +
                 measures + ") after the double-precision solve ended: " + sol->message;
  KeepLowerUpperBound(sol->cert, &best);
  *sol = std::move(best);
}

Solution Solve(const ConicProblem& problem, const Settings& settings) {
  const auto start = Clock::now();
  Solver solver;
  std::string why;
  // Copy only when needed: the copy and the sort cost as much as a tiny solve.
  ConicProblem normalized;
  const bool copy = !problem.IsNormalized();
  if (copy) {
    normalized = problem;
    normalized.Normalize();
  }
  if (!solver.Setup(copy ? normalized : problem, settings, &why)) {
    Solution sol;
    sol.status = Status::InvalidInput;
    sol.message = why;
    return sol;
  }
  const double setup_s = Seconds(start);
  Solution sol = solver.Solve();
  sol.time.setup_s = setup_s;
  return sol;
}

const char* ToString(Status s) {
  switch (s) {
    case Status::Solved: return "solved";
    case Status::AlmostSolved: return "almost_solved";
    case Status::PrimalInfeasible: return "primal_infeasible";
    case Status::DualInfeasible: return "dual_infeasible";
    case Status::MaxIterations: return "max_iterations";
    case Status::MaxTime: return "max_time";
    case Status::NumericalError: return "numerical_error";
    case Status::InvalidInput: return "invalid_input";
  }
  return "?";
}

}  // namespace certigeo::sdp
