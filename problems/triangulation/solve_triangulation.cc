// Triangulate(): relaxation solve, recovery, certificate; BuildRelaxationSdp().
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Dense>

#include "problems/triangulation/dual_certificate.h"
#include "problems/triangulation/geometry.h"
#include "problems/triangulation/qcqp.h"
#include "problems/triangulation/refine.h"
#include "problems/triangulation/relaxations.h"
#include "problems/triangulation/triangulation.h"
#include "sdp/solver.h"

namespace certigeo::triangulation {

using internal::ScaledScene;

sdp::ConicProblem BuildRelaxationSdp(const TriangulationProblem& problem, Relaxation r,
                                     double* objective_scale) {
  const ScaledScene s = internal::MakeScaledScene(problem);
  if (objective_scale) *objective_scale = s.px2_per_unit;
  return internal::ToConic(internal::BuildQcqp(s, r, /*paper_form=*/false));
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A candidate from a cheap search: every view pair triangulated (DLT), scored by the
// objective, the best one polished on its inliers.
Eigen::Vector3d LocalCandidate(const TriangulationProblem& problem, const ScaledScene& s,
                               bool robust) {
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_f = std::numeric_limits<double>::infinity();
  Eigen::Vector3d X;
  if (!robust) {
    std::vector<int> all;
    for (int i = 0; i < s.n; ++i) all.push_back(i);
    if (internal::DltScaled(s, s.obs, all, &X)) {
      best = X;
      best_f = internal::Objective(problem, false, X, nullptr);
    }
  }
  for (int i = 0; i < s.n && robust; ++i) {
    for (int j = i + 1; j < s.n; ++j) {
      if (!internal::DltScaled(s, s.obs, {i, j}, &X)) continue;
      const double f = internal::Objective(problem, true, X, nullptr);
      if (f < best_f) {
        best_f = f;
        best = X;
      }
    }
  }
  if (!std::isfinite(best_f)) return best;
  return internal::PolishCandidate(problem, robust, best, {});
}

// Inlier set used to lift a point into the relaxation: the TLS inliers, padded to two views
// (the robust relaxations require sum theta_i >= 2) with the smallest errors.
std::vector<int> LiftInliers(const TriangulationProblem& problem, const Eigen::Vector3d& X) {
  std::vector<int> inl;
  TlsCost(problem, X, &inl);
  if (inl.size() >= 2) return inl;
  std::vector<std::pair<double, int>> e;
  for (int i = 0; i < problem.size(); ++i) {
    Eigen::Vector2d px;
    const double err = internal::Project(problem.cameras[i], X, &px, problem.cheirality)
                           ? (px - problem.observations[i]).squaredNorm()
                           : std::numeric_limits<double>::infinity();
    e.push_back({err, i});
  }
  std::sort(e.begin(), e.end());
  inl = {e[0].second, e[1].second};
  std::sort(inl.begin(), inl.end());
  return inl;
}

// Upper bound on tr(W) over feasible W with <C,W> <= U (objective units); see
// dual_certificate.h: every 2x2 block [1 theta; theta theta] bounds theta to [0,1], and
// tr(Y_i) <= 2 <M_i, Z> + 2 |x~_i|^2 theta_i for the PSD cost pieces.
double TraceBound(const ScaledScene& s, double U) {
  double obs = 0.0;
  for (const auto& x : s.obs) obs += x.squaredNorm();
  return 1.01 * (1.0 + s.n + 2.0 * std::max(U, 0.0) / s.weight + 2.0 * obs) + 1.0;
}

struct Attempt {
  bool certified = false;
  bool dual_certificate = false;
  bool solver_ok = false;
  Eigen::Vector3d X = Eigen::Vector3d::Zero();
  double cost = std::numeric_limits<double>::infinity();
  double bound = -std::numeric_limits<double>::infinity();  // px^2
  std::vector<double> eigenvalues;
  int iterations = 0;
  bool used_tf = false;  ///< inlier-set route: some subset needed TF
  std::string message;
};

bool CostMatchesBound(double cost, double bound, const SolveOptions& o) {
  return std::isfinite(cost) && std::isfinite(bound) &&
         std::abs(cost - bound) <= o.cost_rel_tol * std::max(cost, 1.0);
}

// The smallest TLS cost with at most one inlier: a point on one view's ray.  Every lower bound
// for "at least two inliers" is capped by it to stay valid for the plain TLS problem.
double OneInlierCost(const TriangulationProblem& problem) {
  double total = 0.0, best = std::numeric_limits<double>::infinity();
  for (double t : problem.threshold_px) total += t * t;
  for (double t : problem.threshold_px) best = std::min(best, total - t * t);
  return best;
}

// A point on the ray of the view whose truncation is largest (at the depth of `near` when that
// is in front of the camera, else at the mean distance to the other centres).  That view's
// error is 0 and every other view pays at most its truncation, so the TLS cost is at most
// OneInlierCost().  The relaxations' bounds are capped by that cost, so on a track with no two
// consistent views this point can attain the bound, which proves it optimal.
Eigen::Vector3d OneViewRayPoint(const TriangulationProblem& problem, const Eigen::Vector3d& near) {
  int view = 0;
  for (int i = 1; i < problem.size(); ++i) {
    if (problem.threshold_px[i] > problem.threshold_px[view]) view = i;
  }
  const Camera& cam = problem.cameras[view];
  const Eigen::Vector3d pixel(problem.observations[view].x(), problem.observations[view].y(), 1.0);
  const Eigen::Vector3d ray = cam.K.inverse() * pixel;   // camera frame, z = 1 / K(2,2) > 0
  double depth = (cam.R * near + cam.t).z();
  if (!(depth > 0.0) || !std::isfinite(depth)) {
    const Eigen::Vector3d centre = -cam.R.transpose() * cam.t;
    depth = 0.0;
    for (const Camera& other : problem.cameras) {
      depth += (-other.R.transpose() * other.t - centre).norm();
    }
    depth = std::max(depth / std::max(1, problem.size() - 1), 1e-6);
  }
  // Built in the camera frame and mapped back with R solved (R is a rotation only to 1e-6),
  // so the point projects onto the observation to round-off.
  const Eigen::Vector3d xc = (depth / ray.z()) * ray;
  return cam.R.partialPivLu().solve(xc - cam.t);
}

// z z' is feasible for the relaxation, to round-off (the lift of a true point is; checked, not
// assumed): every equality and inequality, and z in the face that the reduction keeps.
bool LiftFeasible(const internal::Qcqp& q, const Eigen::VectorXd& z) {
  const double tol = 1e-8 * std::max(1.0, z.squaredNorm());
  for (std::size_t k = 0; k < q.eq.size(); ++k) {
    if (std::abs(q.eq[k].Quadratic(z) - q.eq_rhs[k]) > tol) return false;
  }
  for (std::size_t j = 0; j < q.geq.size(); ++j) {
    if (q.geq[j].Quadratic(z) < q.geq_rhs[j] - tol) return false;
  }
  if (q.V.cols() > 0) {
    const Eigen::VectorXd w = q.V.transpose() * z;
    if ((q.V * w - z).norm() > 1e-8 * std::max(1.0, z.norm())) return false;
  }
  return true;
}

// Which parts of SolveOne run: the candidate's dual certificate, the full interior-point
// solve, or both (fast path first).
enum class Stage { kFastPath, kFullSolve, kBoth };

Attempt SolveOne(const TriangulationProblem& problem, const ScaledScene& s, Relaxation r,
                 const SolveOptions& options, const Eigen::Vector3d* candidate,
                 Clock::time_point t0, Stage stage = Stage::kBoth) {
  Attempt a;
  const bool robust = internal::IsRobust(r);
  const internal::Qcqp q = internal::BuildQcqp(s, r, false);
  const double cap = robust ? OneInlierCost(problem) : std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd Vd = q.V.cols() > 0 ? Eigen::MatrixXd(q.V) : Eigen::MatrixXd();
  auto reduce = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    return q.V.cols() > 0 ? Eigen::VectorXd(Vd.transpose() * z) : z;
  };
  // The point's lift z (returned), its reduction *w and its relaxation objective *U.
  auto lift_cost = [&](const Eigen::Vector3d& X, Eigen::VectorXd* w, double* U) {
    Eigen::VectorXd z = internal::LiftPoint(s, r, X, LiftInliers(problem, X));
    *U = q.cost.Quadratic(z);
    *w = reduce(z);
    return z;
  };

  // Fast path: the candidate's multipliers from the KKT conditions, no SDP.
  if (candidate != nullptr) {
    a.X = *candidate;
    a.cost = internal::Objective(problem, robust, a.X, nullptr);
  }
  if (candidate != nullptr && options.dual_certificate_first && stage != Stage::kFullSolve) {
    Eigen::VectorXd w;
    double U = 0.0;
    lift_cost(a.X, &w, &U);
    // The multiplier bound is valid for any y, dependent constraint rows included, so the fast
    // path skips their (for TF/RTF costly, sparse-QR) removal that only the interior-point
    // solver needs.
    const sdp::ConicProblem conic =
        internal::ToConic(q, /*drop_dependent_rows=*/false, /*with_cheirality=*/false);
    // Stop the multiplier search once the bound certifies (half the tolerance, for margin).
    const double target =
        (a.cost - 0.5 * options.cost_rel_tol * std::max(a.cost, 1.0)) / s.px2_per_unit;
    const internal::MultiplierBound mb = internal::CertifyCandidate(
        conic, w, nullptr, TraceBound(s, U), options.multiplier_search_iters, target);
    if (mb.valid) a.bound = std::min(mb.bound * s.px2_per_unit, cap);
    if (CostMatchesBound(a.cost, a.bound, options)) {
      a.certified = a.dual_certificate = true;
      a.eigenvalues = {w.squaredNorm(), 0.0};
      a.message = "certified by the dual certificate of the local candidate";
      return a;
    }
  }

  if (stage == Stage::kFastPath) {
    a.message = "no dual certificate for the local candidate";
    return a;
  }
  const int m_estimate = static_cast<int>(q.eq.size() + q.geq.size());
  if (options.max_sdp_constraints > 0 && m_estimate > options.max_sdp_constraints) {
    if (candidate == nullptr) {
      a.X = LocalCandidate(problem, s, robust);
      a.cost = internal::Objective(problem, robust, a.X, nullptr);
    }
    a.message = "no dual certificate for the local candidate, and the relaxation's " +
                std::to_string(m_estimate) + " constraints exceed the full-solve limit (" +
                std::to_string(options.max_sdp_constraints) + "): bound from the multipliers";
    return a;
  }
  sdp::Settings settings;
  settings.tol_gap_rel = options.sdp_tol_gap_rel;
  settings.threads = options.sdp_threads;
  if (options.time_limit_s > 0) {
    settings.time_limit_s = std::max(1e-3, options.time_limit_s - Seconds(t0));
  }
  const sdp::ConicProblem conic = internal::ToConic(q);
  const sdp::Solution sol = sdp::Solve(conic, settings);
  a.iterations = sol.iterations;
  a.solver_ok = sdp::IsOptimal(sol.status);
  if (sol.X.blocks.empty() || sol.y.size() != conic.num_vars()) {
    a.message = std::string("SDP solver: ") + sdp::ToString(sol.status) + " " + sol.message;
    return a;
  }
  const Eigen::MatrixXd Z = internal::LiftedMatrix(q, sol.X.blocks[0]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Z, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd ev = eig.eigenvalues();
  const int ne = static_cast<int>(ev.size());
  for (int k = 0; k < std::min(5, ne); ++k) a.eigenvalues.push_back(ev(ne - 1 - k));
  const bool rank_one = a.eigenvalues.size() >= 2 && a.eigenvalues[0] > 0 &&
                        a.eigenvalues[1] / a.eigenvalues[0] < options.rank_tol;

  // Recovery: rounding, then refinement; keep the better of it and the local candidate.
  Eigen::Vector3d Xr;
  std::vector<int> inl;
  if (internal::RoundSolution(s, r, Z, &Xr, &inl)) {
    const Eigen::Vector3d Xp = internal::PolishCandidate(problem, robust, Xr, inl);
    const double f = internal::Objective(problem, robust, Xp, nullptr);
    if (f < a.cost || !std::isfinite(a.cost)) {
      a.X = Xp;
      a.cost = f;
    }
  }
  // Bounds: the solver's safe one (its y is dual feasible), and the solver's y corrected to the
  // recovered point's KKT conditions (also valid for any y; exact when tight).
  double bound = -std::numeric_limits<double>::infinity();
  if (std::isfinite(sol.cert.safe_upper_bound)) bound = -sol.cert.safe_upper_bound;
  Eigen::VectorXd lift_z, lift_w;  // the recovered point's lift, kept for the rank-one test
  double lift_U = 0.0;
  if (std::isfinite(a.cost)) {
    lift_z = lift_cost(a.X, &lift_w, &lift_U);
    const Eigen::VectorXd& w = lift_w;
    const double U = lift_U;
    const double tb = TraceBound(s, U);
    const internal::MultiplierBound plain = internal::BoundFromMultipliers(conic, sol.y, tb, nullptr);
    if (plain.valid) bound = std::max(bound, plain.bound);
    const internal::MultiplierBound mb = internal::CertifyCandidate(conic, w, &sol.y, tb);
    if (mb.valid) bound = std::max(bound, mb.bound);
  }
  if (std::isfinite(bound)) a.bound = std::max(a.bound, std::min(bound * s.px2_per_unit, cap));
  // The interior-point solution lies in the relative interior of the optimal face, so it has
  // rank > 1 whenever the optimum is not unique (e.g. ties between inlier sets).  A rank-one
  // optimum is then exhibited directly: the recovered point's lift, feasible and attaining the
  // (uncapped) relaxation bound.
  const bool lift_optimal =
      !rank_one && lift_z.size() > 0 && std::isfinite(bound) && LiftFeasible(q, lift_z) &&
      CostMatchesBound(lift_U * s.px2_per_unit, bound * s.px2_per_unit, options);
  a.certified = (rank_one || lift_optimal) && CostMatchesBound(a.cost, a.bound, options);
  std::string ipm_rank;
  if (a.certified && !rank_one) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1e",
                  a.eigenvalues.size() >= 2 && a.eigenvalues[0] > 0
                      ? a.eigenvalues[1] / a.eigenvalues[0]
                      : 0.0);
    ipm_rank = buf;
    a.eigenvalues = {lift_w.squaredNorm(), 0.0};
  }
  if (!a.solver_ok && !std::isfinite(a.bound)) {
    a.message = std::string("SDP solver: ") + sdp::ToString(sol.status) + " " + sol.message;
  } else if (a.certified && !rank_one) {
    a.message = "certified: the recovered point's lift is a rank-one optimum of the relaxation "
                "(feasible, attains the bound; the interior-point solution has lambda2/lambda1 " +
                ipm_rank + ": the optimum is not unique)";
  } else if (a.certified) {
    a.message = "certified: rank-one relaxed solution, cost equals the bound";
  } else if (!rank_one) {
    a.message = "relaxation not tight (rank > 1): rounded solution";
  } else {
    a.message = "rank-one relaxed solution but the recovered point's cost exceeds the bound "
                "(e.g. coplanar cameras, Appendix A)";
  }
  return a;
}

// The inlier-set route.  A point whose outlier views are O and inliers S costs
// sum_O c_i + sum_S r_i^2 >= sum_O c_i + L2*(S), L2*(S) the plain least-squares optimum on S.
// With K the fewest views whose smallest truncations sum to at least the candidate's cost
// (F_K), every O with |O| >= K costs at least the candidate, so
//     TLS optimum >= min( F_K, min_{|O| < K} sum_O c_i + LB(S) ),
// LB(S) the non-robust T (else TF) relaxation's bound on L2*(S), 0 when |S| < 2.  Cheap when
// K is small: K = 1 (every view an inlier below the smallest truncation) is one T solve on all
// views.  T stays tight on coplanar-centre tracks (every 3-view track) where RT is not, so
// this certifies most of them without the much larger RTF.
Attempt InlierSetAttempt(const TriangulationProblem& problem, const SolveOptions& options,
                         const Eigen::Vector3d& X0, Clock::time_point t0) {
  const int n = problem.size();
  std::vector<double> c(n);
  for (int i = 0; i < n; ++i) c[i] = problem.threshold_px[i] * problem.threshold_px[i];
  std::vector<double> sorted_c = c;
  std::sort(sorted_c.begin(), sorted_c.end());

  Attempt a;
  a.X = X0;
  a.cost = TlsCost(problem, X0, nullptr);
  SolveOptions sub_options = options;
  int solves = 0, set_solves = 0;  // every relaxation solve; those on sets of > 2 views
  bool all_dual = true, used_tf = false;
  // The least-squares bound of the views in `in` (T, then TF when T's bound is short of
  // `need`); its optimum in *point.  0 (valid) when the views fail validation.
  auto bound_views = [&](const std::vector<bool>& in, double need, Eigen::Vector3d* point,
                         std::vector<double>* eigenvalues) -> double {
    std::vector<int> views;
    for (int i = 0; i < n; ++i) {
      if (in[i]) views.push_back(i);
    }
    TriangulationProblem sub = internal::ViewSubset(problem, views, Relaxation::T);
    if (sub.size() < 2 || !sub.Validate(nullptr)) return 0.0;
    if (options.time_limit_s > 0) {
      sub_options.time_limit_s = std::max(1e-3, options.time_limit_s - Seconds(t0));
    }
    TriangulationResult rs = Triangulate(sub, sub_options);
    ++solves;
    if (!rs.certified && !(rs.lower_bound >= need)) {
      sub.relaxation = Relaxation::TF;
      const TriangulationResult tf = Triangulate(sub, sub_options);
      ++solves;
      used_tf = true;
      if (tf.lower_bound > rs.lower_bound || tf.certified) rs = tf;
    }
    all_dual = all_dual && rs.dual_certificate;
    *point = rs.point;
    if (eigenvalues) *eigenvalues = rs.eigenvalues;
    return std::isfinite(rs.lower_bound) ? std::max(0.0, rs.lower_bound) : 0.0;
  };
  // Two-view bounds, computed when first needed: L2*(S) >= L2*(pair) for every pair in S, which
  // settles every set holding a view that no pair with the others explains, without a solve.
  std::vector<double> pair_lb(static_cast<std::size_t>(n) * n,
                              std::numeric_limits<double>::quiet_NaN());
  auto pair_bound = [&](int i, int j) {
    double& v = pair_lb[static_cast<std::size_t>(i) * n + j];
    if (std::isnan(v)) {
      std::vector<bool> in(n, false);
      in[i] = in[j] = true;
      Eigen::Vector3d unused;
      v = bound_views(in, std::numeric_limits<double>::infinity(), &unused, nullptr);
    }
    return v;
  };

  // A subset's optimum may beat the candidate; then the route restarts from it (each restart
  // lowers the cost; a few suffice).
  for (int pass = 0; pass < 5; ++pass) {
    int K = 0;
    double floor_K = 0.0;
    while (K < n && floor_K < a.cost) floor_K += sorted_c[K++];
    double count = 0.0, binom = 1.0;
    for (int k = 0; k < K; ++k) {
      count += binom;
      binom = binom * (n - k) / (k + 1);
    }
    if (options.max_inlier_sets <= 0 || count > options.max_inlier_sets) {
      a.message = "inlier-set route: " + std::to_string(static_cast<long long>(count)) +
                  " outlier sets exceed max_inlier_sets";
      a.bound = -std::numeric_limits<double>::infinity();
      return a;
    }
    const double tol = 0.5 * options.cost_rel_tol * std::max(a.cost, 1.0);
    const double tol_full = options.cost_rel_tol * std::max(a.cost, 1.0);
    double bound = floor_K;
    bool complete = true, better = false;
    std::vector<int> outliers;  // current combination, ascending
    std::vector<double> binding_eigenvalues;
    // Every outlier set of size k < K, in lexicographic order.
    for (int k = 0; k < K && complete && !better; ++k) {
      outliers.resize(k);
      for (int j = 0; j < k; ++j) outliers[j] = j;
      while (true) {
        double base = 0.0;
        std::vector<bool> in(n, true);
        for (int j : outliers) {
          base += c[j];
          in[j] = false;
        }
        double lb = 0.0;
        const double need = a.cost - base - tol_full;  // what this set's bound must reach
        if (a.cost - base > tol && n - k >= 2) {
          if (K >= 2) {  // the pairs first (with K = 1 the one set is solved directly)
            for (int i = 0; i < n && lb < need; ++i) {
              for (int j = i + 1; j < n && lb < need && in[i]; ++j) {
                if (in[j]) lb = std::max(lb, pair_bound(i, j));
              }
            }
          }
          if (lb < need) {
            if (set_solves++ >= options.max_inlier_set_solves) {
              complete = false;
              a.message = "inlier-set route: more than max_inlier_set_solves relaxations needed";
              break;
            }
            Eigen::Vector3d point;
            std::vector<double> ev;
            lb = std::max(lb, bound_views(in, need, &point, &ev));
            if (k == 0 || base + lb < bound) binding_eigenvalues = ev;
            const double moved = TlsCost(problem, point, nullptr);
            if (moved < a.cost - tol) {
              a.X = point;
              a.cost = moved;
              better = true;
              break;
            }
          }
        }
        bound = std::min(bound, base + lb);
        // Past this the minimum can no longer reach the cost: the route cannot certify.
        if (bound < a.cost - tol_full) {
          complete = false;
          break;
        }
        if (options.time_limit_s > 0 && Seconds(t0) > options.time_limit_s) {
          complete = false;
          break;
        }
        // Next combination of k indices out of n.
        int j = k - 1;
        while (j >= 0 && outliers[j] == n - k + j) --j;
        if (j < 0) break;
        ++outliers[j];
        for (int l = j + 1; l < k; ++l) outliers[l] = outliers[l - 1] + 1;
      }
    }
    if (better) continue;
    // Only the minimum over every outlier set is a bound; an interrupted enumeration has none.
    a.bound = complete ? bound : -std::numeric_limits<double>::infinity();
    a.certified = complete && CostMatchesBound(a.cost, a.bound, options);
    a.dual_certificate = a.certified && all_dual;
    a.eigenvalues = binding_eigenvalues;
    a.used_tf = used_tf;
    const std::string relax = used_tf ? "T/TF" : "T";
    if (a.certified && K <= 1) {
      a.message = "certified: every view an inlier below the smallest truncation, and the "
                  "non-robust " + relax + " relaxation's bound equals the cost";
    } else if (a.certified) {
      a.message = "certified by the inlier-set route: every outlier set of at most " +
                  std::to_string(K - 1) + " views bounded by the non-robust " + relax +
                  " relaxation on its inliers or on a pair of them (" +
                  std::to_string(solves) + " solves); the minimum equals the cost";
    } else if (a.message.empty()) {
      a.message = "inlier-set route: the bound does not reach the cost";
    }
    return a;
  }
  a.message = "inlier-set route: a subset's optimum kept improving the candidate";
  a.bound = -std::numeric_limits<double>::infinity();
  return a;
}

// One step of the relaxation sequence.
struct Step {
  Relaxation r;
  Stage stage;
  bool inlier_sets = false;  ///< InlierSetAttempt (r: the relaxation reported for it)
};

// auto: the fast paths first (RT's, then the all-inlier route's), then RT's and RTF's full
// solves; the paper's order (RT, then RTF) when the fast path is off.
std::vector<Step> StepsFor(Relaxation requested, const SolveOptions& options) {
  if (requested != Relaxation::Auto) return {{requested, Stage::kBoth}};
  if (!options.dual_certificate_first) {
    return {{Relaxation::RT, Stage::kBoth}, {Relaxation::RTF, Stage::kBoth}};
  }
  return {{Relaxation::RT, Stage::kFastPath},
          {Relaxation::T, Stage::kBoth, true},
          {Relaxation::RT, Stage::kFullSolve},
          {Relaxation::RTF, Stage::kBoth}};
}

}  // namespace

TriangulationResult Triangulate(const TriangulationProblem& problem, const SolveOptions& options) {
  const Clock::time_point t0 = Clock::now();
  TriangulationResult res;
  std::string why;
  if (!problem.Validate(&why)) {
    res.status = "invalid_input";
    res.message = why;
    return res;
  }
  const ScaledScene s = internal::MakeScaledScene(problem);
  const std::vector<Step> steps = StepsFor(problem.relaxation, options);
  // T and TF requested explicitly score plain least squares; everything else TLS.
  const bool robust_problem =
      problem.relaxation == Relaxation::Auto || internal::IsRobust(problem.relaxation);
  Attempt best;
  Relaxation used = steps.front().r;
  bool have = false;
  Relaxation last_tried = steps.front().r;
  std::optional<Eigen::Vector3d> candidate;
  for (const Step& step : steps) {
    const Relaxation r = step.r;
    if (step.inlier_sets && !candidate) continue;
    last_tried = r;
    if (options.dual_certificate_first && !candidate) {
      candidate = LocalCandidate(problem, s, robust_problem);
    }
    const Eigen::Vector3d* cand = candidate ? &*candidate : nullptr;
    Attempt a = step.inlier_sets ? InlierSetAttempt(problem, options, *cand, t0)
                                 : SolveOne(problem, s, r, options, cand, t0, step.stage);
    res.sdp_iterations += a.iterations;
    // Keep the best point; the largest valid bound (every step bounds the same problem).
    if (!have || a.certified || a.cost < best.cost) {
      const double keep_bound = have ? std::max(best.bound, a.bound) : a.bound;
      best = a;
      best.bound = keep_bound;
      used = a.used_tf ? Relaxation::TF : r;
    } else {
      best.bound = std::max(best.bound, a.bound);
    }
    have = true;
    candidate = best.X;
    if (best.certified) break;
    if (options.time_limit_s > 0 && Seconds(t0) > options.time_limit_s) break;
  }
  // Not certified: the bound is the best over every relaxation tried, so report the last
  // (strongest) one rather than the one whose point happened to be kept.
  if (!best.certified) used = last_tried;
  // Whether the relaxations' point lies behind every camera: the usual sign of a world-to-camera
  // convention error (reported as bad input below), not a track to settle on one view's ray.
  bool in_front = false;
  for (const Camera& cam : problem.cameras) in_front |= internal::Depth(cam, best.X) > 0.0;
  if (options.one_view_fallback && robust_problem && have && !best.certified &&
      (in_front || !problem.cheirality)) {
    const Eigen::Vector3d ray_point = OneViewRayPoint(problem, best.X);
    const double ray_cost = TlsCost(problem, ray_point);
    if (ray_cost < best.cost) {
      best.X = ray_point;
      best.cost = ray_cost;
      // The bound is valid for TLS and this point attains it: optimal, whatever the rank.
      best.certified = CostMatchesBound(ray_cost, best.bound, options);
      if (best.certified) best.eigenvalues.clear();  // the relaxation's rank plays no part
      best.message = best.certified
                         ? "certified: no two views agree; a point on one view's ray attains "
                           "the bound (every other view truncated)"
                         : best.message + "; a point on one view's ray costs less than the "
                                          "rounded solution";
    }
  }
  const bool robust = robust_problem;
  res.relaxation_used = used;
  res.point = best.X;
  res.cost = internal::Objective(problem, robust, best.X, &res.inliers);
  res.lower_bound = best.bound;
  res.gap = res.cost - res.lower_bound;
  res.certified = best.certified;
  res.dual_certificate = best.dual_certificate;
  res.eigenvalues = best.eigenvalues;
  res.message = best.message;
  for (int i = 0; i < problem.size(); ++i) {
    Eigen::Vector2d px;
    res.errors_px.push_back(internal::Project(problem.cameras[i], best.X, &px, problem.cheirality)
                                ? (px - problem.observations[i]).norm()
                                : std::numeric_limits<double>::infinity());
  }
  if (res.certified) {
    res.status = "certified";
  } else if (std::isfinite(res.lower_bound)) {
    res.status = "not_tight";
  } else {
    res.status = "numerical_error";
  }
  if (!in_front && problem.cheirality) {
    res.status = "invalid_input";
    res.certified = false;
    res.message = "the triangulated point lies behind every camera (check R, t conventions: "
                  "world-to-camera x_cam = R X + t)";
  }
  res.time_s = Seconds(t0);
  return res;
}

}  // namespace certigeo::triangulation
