// A downstream program built against an installed certigeo (tests/downstream/CMakeLists.txt):
// solves a 2x2 SDP and a small similarity problem through the public headers and checks the
// answers against their known values.  Exit code 0 only if every check passes.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <certigeo/problems/similarity/solve_similarity.h>
#include <certigeo/sdp/solver.h>
#ifdef CERTIGEO_DOWNSTREAM_HAS_API
#include <certigeo/api/solve_problem.h>
#endif

int CertigeoInstalledHeaderCount();  // all_headers.cc

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// minimize y1 + y2  s.t.  [[y1, 1], [1, y2]] >= 0, i.e. y1, y2 >= 0 and y1 * y2 >= 1:
// the optimum is 2 at y = (1, 1).  SDPA form: Z = y1 E11 + y2 E22 - A0 with A0 = -(E12 + E21).
// y is only determined to about sqrt(gap) (the objective is flat to second order along the
// boundary y1 * y2 = 1), hence the looser tolerance on y than on the objective.
void CheckSdp() {
  using namespace certigeo::sdp;
  ConicProblem p;
  p.cones = {Cone{ConeKind::PSD, 2}};
  p.c = Eigen::Vector2d(1.0, 1.0);
  p.A0.Add(0, 0, 1, -1.0);
  p.A.resize(2);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A[1].Add(0, 1, 1, 1.0);
  p.Normalize();
  const Solution s = Solve(p);
  Check(IsOptimal(s.status), std::string("sdp status optimal (") + ToString(s.status) + ")");
  Check(s.y.size() == 2 && std::abs(s.y[0] - 1.0) < 1e-3 && std::abs(s.y[1] - 1.0) < 1e-3,
        "sdp y = (1, 1)");
  Check(s.y.size() == 2 && std::abs(p.c.dot(s.y) - 2.0) < 1e-6, "sdp objective = 2");
}

// 10 exact correspondences of v = 2 R u + t plus 3 gross outliers.
struct Scene {
  std::vector<Eigen::Vector3d> source, target;
  Eigen::Matrix3d R;
  Eigen::Vector3d t{0.5, -1.0, 3.0};
  double scale = 2.0;
  int num_inliers = 10;
};

Scene MakeScene() {
  Scene sc;
  sc.R = Eigen::AngleAxisd(std::numbers::pi / 6, Eigen::Vector3d(1, 2, 3).normalized())
             .toRotationMatrix();
  for (int i = 0; i < 13; ++i) {
    const double a = 0.7 * i;
    const Eigen::Vector3d u(std::cos(a) * (1 + 0.1 * i), std::sin(a), 0.3 * i - 1.0);
    Eigen::Vector3d v = sc.scale * (sc.R * u) + sc.t;
    if (i >= sc.num_inliers) v += Eigen::Vector3d(4.0 + i, -3.0 * i, 2.5);  // outlier
    sc.source.push_back(u);
    sc.target.push_back(v);
  }
  return sc;
}

void CheckSimilarity(const Scene& sc) {
  using namespace certigeo::similarity;
  SimilarityData data;
  data.source = sc.source;
  data.target = sc.target;
  data.epsilon = 0.05;
  SolveOptions options;
  options.time_limit_s = 30;
  const SolveResult r = SolveSimilarity(data, options);
  Check(r.status == "optimal", "similarity status optimal (" + r.status + ")");
  Check(r.num_inliers == sc.num_inliers && r.upper_bound == sc.num_inliers,
        "similarity certified consensus = " + std::to_string(r.num_inliers) + " / bound " +
            std::to_string(r.upper_bound));
  std::vector<int> expected;
  for (int i = 0; i < sc.num_inliers; ++i) expected.push_back(i);
  Check(r.inliers == expected, "similarity inliers are the planted ones");
  Check(std::abs(r.model.scale - sc.scale) < 1e-4 && (r.model.R - sc.R).norm() < 1e-4 &&
            (r.model.t - sc.t).norm() < 1e-4,
        "similarity model = the planted transform");
}

#ifdef CERTIGEO_DOWNSTREAM_HAS_API
void CheckApi(const Scene& sc) {
  namespace api = certigeo::api;
  nlohmann::json problem = {{"kind", "similarity"}, {"epsilon", 0.05}};
  for (std::size_t i = 0; i < sc.source.size(); ++i) {
    const Eigen::Vector3d& u = sc.source[i];
    const Eigen::Vector3d& v = sc.target[i];
    problem["source"].push_back({u.x(), u.y(), u.z()});
    problem["target"].push_back({v.x(), v.y(), v.z()});
  }
  api::SolveRequest request;
  request.time_limit_s = 30;
  const api::SolveResponse r = api::SolveProblem(problem, request);
  Check(r.outcome == api::Outcome::Certified,
        std::string("api::SolveProblem outcome certified (") + api::ToString(r.outcome) + ")");
  Check(r.result.value("num_inliers", -1) == sc.num_inliers, "api result num_inliers");
  Check(r.result.contains("model") && std::abs(r.result["model"].value("scale", 0.0) - sc.scale) < 1e-4,
        "api result model scale");

  const api::SolveResponse bad = api::SolveProblem({{"kind", "no_such_kind"}}, request);
  Check(bad.outcome == api::Outcome::BadInput && !bad.error.empty(),
        "api::SolveProblem rejects an unknown kind");
}
#endif

}  // namespace

int main() {
  Check(CertigeoInstalledHeaderCount() > 0,
        "installed headers compile (" + std::to_string(CertigeoInstalledHeaderCount()) + ")");
  CheckSdp();
  const Scene scene = MakeScene();
  CheckSimilarity(scene);
#ifdef CERTIGEO_DOWNSTREAM_HAS_API
  CheckApi(scene);
#else
  std::printf("note: the installed certigeo has no certigeo::api target; api checks not built\n");
#endif
  std::printf("%s: %d failure(s)\n", failures == 0 ? "PASS" : "FAIL", failures);
  return failures == 0 ? 0 : 1;
}
