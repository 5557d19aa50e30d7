// certigeo._core: a thin pybind11 layer over the api library (api/*.h).  Problems and results
// cross as JSON text, so a Python result has exactly the fields `certigeo solve --json` prints;
// python/certigeo/__init__.py turns them into NumPy-friendly Result objects.  Every solve runs
// with the GIL released, so Python threads (and Ray's worker threads) can solve in parallel.
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "api/batch.h"
#include "api/sdp_result.h"
#include "api/solve_problem.h"
#include "sdp/blas.h"
#include "sdp/problem.h"
#include "sdp/sdpa_io.h"
#include "sdp/settings.h"

namespace py = pybind11;

namespace {

using certigeo::api::Outcome;
using certigeo::api::SolveRequest;

// (outcome, result JSON, error): the shape every solve returns to Python.
using Reply = std::tuple<std::string, std::string, std::string>;

// The exact text `certigeo` writes: compact, invalid UTF-8 replaced rather than throwing.
std::string Dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

SolveRequest MakeRequest(double time_limit_s, int threads, std::uint64_t seed, bool no_lmi,
                         bool no_scale_bounds, const std::string& formulation,
                         const std::string& export_sdpa) {
  SolveRequest r;
  r.time_limit_s = time_limit_s;
  r.threads = threads;
  r.seed = seed;
  r.no_lmi = no_lmi;
  r.no_scale_bounds = no_scale_bounds;
  r.formulation = formulation;
  r.export_sdpa = export_sdpa;
  return r;
}

Reply SolveProblemText(const std::string& problem_text, double time_limit_s, int threads,
                       std::uint64_t seed, bool no_lmi, bool no_scale_bounds,
                       const std::string& formulation, const std::string& export_sdpa) {
  const SolveRequest request = MakeRequest(time_limit_s, threads, seed, no_lmi, no_scale_bounds,
                                           formulation, export_sdpa);
  py::gil_scoped_release release;
  const nlohmann::json problem = nlohmann::json::parse(problem_text, nullptr, false);
  if (problem.is_discarded()) return {"bad_input", "{}", "malformed JSON"};
  const certigeo::api::SolveResponse r = certigeo::api::SolveProblem(problem, request);
  return {certigeo::api::ToString(r.outcome), r.result.is_null() ? "{}" : Dump(r.result),
          r.error};
}

certigeo::sdp::Settings MakeSettings(int max_iter, double time_limit_s, double tol_gap_rel,
                                     double tol_feas, bool verbose, int threads) {
  certigeo::sdp::Settings s;
  s.max_iter = max_iter;
  s.threads = threads;
  s.time_limit_s = time_limit_s;
  s.tol_gap_rel = tol_gap_rel;
  s.tol_feas = tol_feas;
  s.verbose = verbose;
  return s;
}

// Optional parts of the solution the CLI's JSON does not carry: y, X, Z (Python users want the
// matrices).  Vector cones come out as 1-D lists, PSD blocks as nested rows.
nlohmann::json BlocksJson(const certigeo::sdp::BlockMatrix& m,
                          const std::vector<certigeo::sdp::Cone>& cones) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < m.blocks.size(); ++k) {
    const Eigen::MatrixXd& b = m.blocks[k];
    const bool psd = k < cones.size() && cones[k].kind == certigeo::sdp::ConeKind::PSD;
    nlohmann::json block = nlohmann::json::array();
    for (Eigen::Index r = 0; r < b.rows(); ++r) {
      if (psd) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index c = 0; c < b.cols(); ++c) row.push_back(b(r, c));
        block.push_back(row);
      } else {
        block.push_back(b(r, 0));
      }
    }
    out.push_back(block);
  }
  return out;
}

// Reply plus the solution arrays as a second JSON object (empty for bad input).
using SdpReply = std::tuple<std::string, std::string, std::string, std::string>;

SdpReply ToSdpReply(const certigeo::api::SdpResponse& r,
                    const std::vector<certigeo::sdp::Cone>& cones) {
  nlohmann::json arrays = nlohmann::json::object();
  if (r.outcome != Outcome::BadInput || r.solution.y.size() > 0) {
    arrays["y"] = std::vector<double>(r.solution.y.data(),
                                      r.solution.y.data() + r.solution.y.size());
    arrays["X"] = BlocksJson(r.solution.X, cones);
    arrays["Z"] = BlocksJson(r.solution.Z, cones);
  }
  return {certigeo::api::ToString(r.outcome), r.result.is_null() ? "{}" : Dump(r.result),
          r.error, Dump(arrays)};
}

SdpReply SolveSdpaFileText(const std::string& path, int max_iter, double time_limit_s,
                           double tol_gap_rel, double tol_feas, bool verbose, int threads) {
  const certigeo::sdp::Settings settings =
      MakeSettings(max_iter, time_limit_s, tol_gap_rel, tol_feas, verbose, threads);
  certigeo::api::SdpResponse r;
  {
    py::gil_scoped_release release;
    r = certigeo::api::SolveSdpaFile(path, settings);
  }
  // The cone kinds only shape the X/Z output (PSD blocks as matrices, vector cones as
  // vectors); a 1x1 block is ambiguous from X alone, so read the block structure again.
  std::vector<certigeo::sdp::Cone> cones;
  if (r.outcome != Outcome::BadInput) {
    certigeo::sdp::SdpaError error;
    if (const auto problem = certigeo::sdp::ReadSdpa(path, &error)) cones = problem->cones;
  }
  return ToSdpReply(r, cones);
}

certigeo::sdp::ConeKind ParseConeKind(const std::string& name) {
  if (name == "psd") return certigeo::sdp::ConeKind::PSD;
  if (name == "nonnegative") return certigeo::sdp::ConeKind::Nonnegative;
  if (name == "second_order") return certigeo::sdp::ConeKind::SecondOrder;
  if (name == "zero") return certigeo::sdp::ConeKind::Zero;
  throw py::value_error("cone kind must be psd, nonnegative, second_order or zero, got \"" +
                        name + "\"");
}

using Dense = py::array_t<double, py::array::c_style | py::array::forcecast>;

// One block-diagonal matrix given as a list of dense blocks (PSD: n x n, vector cones: n).
// PSD blocks contribute their upper triangle; symmetry is checked by the Python layer.
certigeo::sdp::SparseBlockMatrix ReadBlocks(const std::vector<certigeo::sdp::Cone>& cones,
                                            const std::vector<Dense>& blocks,
                                            const std::string& what) {
  if (blocks.size() != cones.size()) {
    throw py::value_error(what + " has " + std::to_string(blocks.size()) + " blocks, expected " +
                          std::to_string(cones.size()));
  }
  certigeo::sdp::SparseBlockMatrix m;
  for (std::size_t k = 0; k < cones.size(); ++k) {
    const auto& b = blocks[k];
    const int n = cones[k].dim;
    const std::string where = what + " block " + std::to_string(k);
    if (cones[k].kind == certigeo::sdp::ConeKind::PSD) {
      if (b.ndim() != 2 || b.shape(0) != n || b.shape(1) != n) {
        throw py::value_error(where + " must be " + std::to_string(n) + "x" + std::to_string(n));
      }
      const auto v = b.unchecked<2>();
      for (int r = 0; r < n; ++r) {
        for (int c = r; c < n; ++c) {
          if (v(r, c) != 0.0) m.Add(static_cast<int>(k), r, c, v(r, c));
        }
      }
    } else {
      if (b.ndim() != 1 || b.shape(0) != n) {
        throw py::value_error(where + " must be a vector of length " + std::to_string(n));
      }
      const auto v = b.unchecked<1>();
      for (int r = 0; r < n; ++r) {
        if (v(r) != 0.0) m.Add(static_cast<int>(k), r, r, v(r));
      }
    }
  }
  m.Normalize();
  return m;
}

// A ConicProblem in SDPA's convention (docs/sdp.md): min c'y s.t. sum y_i A_i - A0 in K.
SdpReply SolveConic(const std::vector<std::pair<std::string, int>>& cone_specs, const Dense& c,
                    const std::vector<Dense>& a0, const std::vector<std::vector<Dense>>& a,
                    int max_iter, double time_limit_s, double tol_gap_rel, double tol_feas,
                    bool verbose, int threads) {
  certigeo::sdp::ConicProblem problem;
  for (const auto& [kind, dim] : cone_specs) {
    certigeo::sdp::Cone cone;
    cone.kind = ParseConeKind(kind);
    cone.dim = dim;
    problem.cones.push_back(cone);
  }
  if (c.ndim() != 1 || static_cast<std::size_t>(c.shape(0)) != a.size()) {
    throw py::value_error("c must be a vector with one entry per constraint matrix (" +
                          std::to_string(a.size()) + ")");
  }
  problem.c = Eigen::Map<const Eigen::VectorXd>(c.data(), c.shape(0));
  problem.A0 = ReadBlocks(problem.cones, a0, "A0");
  for (std::size_t i = 0; i < a.size(); ++i) {
    problem.A.push_back(ReadBlocks(problem.cones, a[i], "A[" + std::to_string(i) + "]"));
  }
  const certigeo::sdp::Settings settings =
      MakeSettings(max_iter, time_limit_s, tol_gap_rel, tol_feas, verbose, threads);
  certigeo::api::SdpResponse r;
  {
    py::gil_scoped_release release;
    r = certigeo::api::SolveSdp(problem, settings);
  }
  return ToSdpReply(r, problem.cones);
}

std::string SolveBatchLineText(std::size_t index, const std::string& line, double time_limit_s,
                               int threads, std::uint64_t seed, bool no_lmi,
                               bool no_scale_bounds, const std::string& formulation) {
  const SolveRequest request =
      MakeRequest(time_limit_s, threads, seed, no_lmi, no_scale_bounds, formulation, "");
  py::gil_scoped_release release;
  return Dump(certigeo::api::SolveBatchLine(index, line, request));
}

// (finished indices, exit code of each); raises OSError when the file cannot be used.
std::pair<std::vector<std::size_t>, std::map<std::size_t, int>> LoadFinishedIndices(
    const std::string& out_path) {
  std::set<std::size_t> finished;
  std::map<std::size_t, int> exit_codes;
  std::string why;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = certigeo::api::LoadFinished(out_path, &finished, &why, &exit_codes);
  }
  if (!ok) {
    PyErr_SetString(PyExc_OSError, why.c_str());
    throw py::error_already_set();
  }
  return {std::vector<std::size_t>(finished.begin(), finished.end()), exit_codes};
}

std::pair<std::size_t, std::size_t> ParseShardText(const std::string& text) {
  certigeo::api::Shard shard;
  std::string why;
  if (!certigeo::api::ParseShard(text, &shard, &why)) throw py::value_error(why);
  return {shard.index, shard.count};
}

int ExitCodeOf(const std::string& outcome) {
  if (outcome == "certified") return certigeo::api::ExitCode(Outcome::Certified);
  if (outcome == "uncertified") return certigeo::api::ExitCode(Outcome::Uncertified);
  if (outcome == "bad_input") return certigeo::api::ExitCode(Outcome::BadInput);
  throw py::value_error("outcome must be certified, uncertified or bad_input");
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "certigeo C++ core (api/*.h): JSON problems in, JSON results out";

  m.def("solve_problem", &SolveProblemText, py::arg("problem_json"),
        py::arg("time_limit_s") = 0.0, py::arg("threads") = 0, py::arg("seed") = 0,
        py::arg("no_lmi") = false, py::arg("no_scale_bounds") = false,
        py::arg("formulation") = "per_point", py::arg("export_sdpa") = "",
        "api::SolveProblem: problem JSON text -> (outcome, result JSON text, error)");
  m.def("problem_kinds", &certigeo::api::ProblemKinds, "The supported values of \"kind\"");
  m.def("exit_code", &ExitCodeOf, py::arg("outcome"),
        "The CLI exit code (0/1/2) of an outcome name");

  m.def("solve_sdpa_file", &SolveSdpaFileText, py::arg("path"), py::arg("max_iter") = 100,
        py::arg("time_limit_s") = 0.0, py::arg("tol_gap_rel") = 1e-8, py::arg("tol_feas") = 1e-8,
        py::arg("verbose") = false, py::arg("threads") = 0,
        "api::SolveSdpaFile -> (outcome, result JSON, error, solution JSON {y, X, Z})");
  m.def("solve_conic", &SolveConic, py::arg("cones"), py::arg("c"), py::arg("A0"), py::arg("A"),
        py::arg("max_iter") = 100, py::arg("time_limit_s") = 0.0, py::arg("tol_gap_rel") = 1e-8,
        py::arg("tol_feas") = 1e-8, py::arg("verbose") = false, py::arg("threads") = 0,
        "api::SolveSdp on min c'y s.t. sum y_i A_i - A0 in K (SDPA convention); cones is a list "
        "of (kind, dim), matrices are lists of dense blocks");

  m.def("solve_batch_line", &SolveBatchLineText, py::arg("index"), py::arg("line"),
        py::arg("time_limit_s") = 0.0, py::arg("threads") = 0, py::arg("seed") = 0,
        py::arg("no_lmi") = false, py::arg("no_scale_bounds") = false,
        py::arg("formulation") = "per_point",
        "api::SolveBatchLine: the result line (without newline) `certigeo batch` writes");
  m.def("load_finished", &LoadFinishedIndices, py::arg("out_path"),
        "api::LoadFinished: (sorted finished indices, {index: exit_code}); cuts a torn last "
        "line off the file");
  m.def("parse_shard", &ParseShardText, py::arg("text"), "api::ParseShard: 'i/N' -> (i, N)");
  m.def("blas_core", &certigeo::sdp::BlasCoreName,
        "sdp::BlasCoreName: OpenBLAS's name of the kernels in use ('' if not OpenBLAS)");
  m.def("suggested_openblas_core", &certigeo::sdp::SuggestedOpenBlasCore,
        "sdp::SuggestedOpenBlasCore: a better OPENBLAS_CORETYPE for this CPU, or ''");
}
