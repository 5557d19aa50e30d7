"""certigeo: robust geometric vision solved to a certified global optimum.

Each solver builds the problem JSON that ``certigeo solve`` reads (docs/<kind>.md), solves it
in C++ with the GIL released, and returns a :class:`Result` carrying every field of the CLI's
JSON (status, inliers, bound, model, certificate...).  See docs/python.md.

    >>> import numpy as np, certigeo
    >>> r = certigeo.solve_similarity(src, dst, epsilon=0.05)
    >>> r.certified, r.num_inliers, r.model.R          # bool, int, 3x3 ndarray
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Mapping, Sequence

import numpy as np

from . import _core
from ._result import Fields, Result

__all__ = [
    "Fields",
    "blas_kernels",
    "Result",
    "problem_kinds",
    "solve_absolute_pose",
    "solve_problem",
    "solve_relative_pose",
    "solve_sdp",
    "solve_similarity",
    "triangulate",
]
__version__ = "0.1.0"


def blas_kernels() -> dict[str, str]:
    """Which OpenBLAS kernels this process runs, and a better choice when there is one.

    Debian 12's OpenBLAS falls back to its generic "Prescott" kernels on CPUs newer than it
    (docs/sdp.md, "BLAS kernels"); OpenBLAS reads OPENBLAS_CORETYPE only when it loads, so set
    it to ``suggested_openblas_coretype`` in the environment before Python starts.
    """
    return {
        "core": _core.blas_core(),
        "suggested_openblas_coretype": _core.suggested_openblas_core(),
    }


def problem_kinds() -> list[str]:
    """The supported values of a problem's "kind"."""
    return list(_core.problem_kinds())


# ---------------------------------------------------------------------------------------------
# Input validation: shapes and finiteness, with the argument's name in the message.


def _array(value: Any, name: str, shape: tuple) -> np.ndarray:
    """A finite float64 array of the given shape (None in `shape` = any length, same for all)."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be a numeric array: {e}") from None
    want = "x".join("n" if s is None else str(s) for s in shape)
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
        raise ValueError(f"{name} must have shape ({want}), got {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise ValueError(f"{name} must be finite (entry {tuple(int(i) for i in bad)} is {a[tuple(bad)]})")
    return a


def _points(value: Any, name: str, dim: int) -> np.ndarray:
    return _array(value, name, (None, dim))


def _scalar(value: Any, name: str, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {type(value).__name__}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    if positive and v <= 0:
        raise ValueError(f"{name} must be > 0, got {v}")
    return v


def _same_length(a: np.ndarray, b: np.ndarray, na: str, nb: str) -> None:
    if len(a) != len(b):
        raise ValueError(f"{na} and {nb} must have the same number of rows ({len(a)} != {len(b)})")


def _rows(a: np.ndarray) -> list:
    return a.tolist()


# ---------------------------------------------------------------------------------------------
# The common solve path.


def _options(time_limit: float, threads: int, seed: int) -> dict:
    time_limit = _scalar(time_limit, "time_limit")
    if time_limit < 0:
        raise ValueError(f"time_limit must be >= 0 (0 = none), got {time_limit}")
    if not isinstance(threads, (int, np.integer)) or threads < 0:
        raise ValueError(f"threads must be an integer >= 0 (0 = all cores), got {threads!r}")
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    return {"time_limit_s": time_limit, "threads": int(threads), "seed": int(seed)}


def _solve(problem: Mapping, *, time_limit: float = 0.0, threads: int = 0, seed: int = 0,
           no_lmi: bool = False, no_scale_bounds: bool = False, formulation: str = "per_point",
           export_sdpa: str | os.PathLike | None = None) -> Result:
    if formulation not in ("per_point", "faithful"):
        raise ValueError(f'formulation must be "per_point" or "faithful", got {formulation!r}')
    try:
        text = json.dumps(problem, allow_nan=False)
    except ValueError as e:
        raise ValueError(f"the problem must hold finite numbers only: {e}") from None
    except TypeError as e:
        raise ValueError(f"the problem is not JSON data: {e}") from None
    outcome, result_json, error = _core.solve_problem(
        text, no_lmi=bool(no_lmi), no_scale_bounds=bool(no_scale_bounds),
        formulation=formulation, export_sdpa=os.fspath(export_sdpa) if export_sdpa else "",
        **_options(time_limit, threads, seed))
    if outcome == "bad_input":
        raise ValueError(error or "invalid problem")
    return Result(outcome, result_json)


def solve_problem(problem: Mapping | str | os.PathLike, *, time_limit: float = 0.0,
                  threads: int = 0, seed: int = 0, no_lmi: bool = False,
                  no_scale_bounds: bool = False, formulation: str = "per_point",
                  export_sdpa: str | os.PathLike | None = None) -> Result:
    """Solves a problem object of any kind (the dict `certigeo solve FILE` reads).

    `problem` is a dict with a "kind" (see problem_kinds()) or the path of a JSON file.
    Options are those of `certigeo solve`.  Raises ValueError with the C++ message when the
    problem is invalid.
    """
    if isinstance(problem, (str, os.PathLike)):
        path = os.fspath(problem)
        try:
            with open(path, encoding="utf-8") as f:
                problem = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: malformed JSON: {e}") from None
    if not isinstance(problem, Mapping):
        raise ValueError(f"problem must be a dict (JSON object), got {type(problem).__name__}")
    return _solve(dict(problem), time_limit=time_limit, threads=threads, seed=seed,
                  no_lmi=no_lmi, no_scale_bounds=no_scale_bounds, formulation=formulation,
                  export_sdpa=export_sdpa)


def solve_similarity(source, target, epsilon: float, *, scale_range=None,
                     time_limit: float = 0.0, threads: int = 0, seed: int = 0,
                     no_lmi: bool = False, no_scale_bounds: bool = False,
                     formulation: str = "per_point", export_sdpa=None) -> Result:
    """Maximum-consensus similarity transform target ~ s R source + t (docs/similarity.md).

    source, target: (n, 3) corresponding points; epsilon: inlier threshold (target units);
    scale_range: optional (s_min, s_max).  Result: model.scale / .R / .t, inliers,
    num_inliers, upper_bound (proven maximum), status...
    """
    src = _points(source, "source", 3)
    dst = _points(target, "target", 3)
    _same_length(src, dst, "source", "target")
    problem: dict = {"kind": "similarity", "source": _rows(src), "target": _rows(dst),
                     "epsilon": _scalar(epsilon, "epsilon")}
    if scale_range is not None:
        problem["scale_range"] = _rows(_array(scale_range, "scale_range", (2,)))
    return _solve(problem, time_limit=time_limit, threads=threads, seed=seed, no_lmi=no_lmi,
                  no_scale_bounds=no_scale_bounds, formulation=formulation,
                  export_sdpa=export_sdpa)


def solve_absolute_pose(points, pixels, K, epsilon: float, *, prior_R=None,
                        max_rotation_deg: float | None = None, camera_center_box=None,
                        time_limit: float = 0.0, threads: int = 0, seed: int = 0,
                        no_lmi: bool = False, formulation: str = "per_point",
                        export_sdpa=None) -> Result:
    """Maximum-consensus camera pose from 2D-3D matches, exact pixel criterion
    (docs/absolute_pose.md).

    points: (n, 3) world points; pixels: (n, 2); K: 3x3 intrinsics; epsilon: pixels.
    Optional: prior_R (3x3) with max_rotation_deg, camera_center_box ((2, 3): min and max
    corner).  Result: model.R / .t (world-to-camera), inliers, errors_px, domain...
    """
    pts = _points(points, "points", 3)
    pix = _points(pixels, "pixels", 2)
    _same_length(pts, pix, "points", "pixels")
    problem: dict = {"kind": "absolute_pose", "points": _rows(pts), "pixels": _rows(pix),
                     "K": _rows(_array(K, "K", (3, 3))), "epsilon": _scalar(epsilon, "epsilon")}
    if prior_R is not None:
        problem["prior_R"] = _rows(_array(prior_R, "prior_R", (3, 3)))
    if max_rotation_deg is not None:
        problem["max_rotation_deg"] = _scalar(max_rotation_deg, "max_rotation_deg")
    if camera_center_box is not None:
        problem["camera_center_box"] = _rows(_array(camera_center_box, "camera_center_box", (2, 3)))
    return _solve(problem, time_limit=time_limit, threads=threads, seed=seed, no_lmi=no_lmi,
                  formulation=formulation, export_sdpa=export_sdpa)


def solve_relative_pose(pixels1, pixels2, K1, K2, epsilon: float, *, time_limit: float = 0.0,
                        threads: int = 0, seed: int = 0) -> Result:
    """Maximum-consensus essential matrix between two calibrated views (docs/relative_pose.md).

    pixels1, pixels2: (n, 2) matches; K1, K2: 3x3 intrinsics; epsilon: the algebraic
    threshold on |x2' E x1| for unit bearing vectors.  Result: model.R / .t / .E, inliers,
    sampson_errors_px...
    """
    p1 = _points(pixels1, "pixels1", 2)
    p2 = _points(pixels2, "pixels2", 2)
    _same_length(p1, p2, "pixels1", "pixels2")
    problem = {"kind": "relative_pose", "pixels1": _rows(p1), "pixels2": _rows(p2),
               "K1": _rows(_array(K1, "K1", (3, 3))), "K2": _rows(_array(K2, "K2", (3, 3))),
               "epsilon": _scalar(epsilon, "epsilon")}
    return _solve(problem, time_limit=time_limit, threads=threads, seed=seed)


def _camera(cam: Any, i: int) -> dict:
    if isinstance(cam, Mapping):
        missing = [k for k in ("K", "R", "t") if k not in cam]
        if missing:
            raise ValueError(f"cameras[{i}] needs K, R and t (missing {', '.join(missing)})")
        K, R, t = cam["K"], cam["R"], cam["t"]
    else:
        try:
            K, R, t = cam
        except (TypeError, ValueError):
            raise ValueError(f"cameras[{i}] must be a dict with K, R, t or a (K, R, t) tuple") from None
    return {"K": _rows(_array(K, f"cameras[{i}].K", (3, 3))),
            "R": _rows(_array(R, f"cameras[{i}].R", (3, 3))),
            "t": _rows(_array(np.reshape(t, -1) if np.size(t) == 3 else t,  # (3,) or (3, 1)
                              f"cameras[{i}].t", (3,)))}


def triangulate(cameras: Sequence, observations, threshold_px, *, relaxation: str = "auto",
                cheirality: bool = True, time_limit: float = 0.0, threads: int = 0,
                seed: int = 0, export_sdpa=None) -> Result:
    """Certified robust (truncated least squares) triangulation of one point
    (docs/triangulation.md).

    cameras: one per view, each {"K", "R", "t"} or a (K, R, t) tuple, world-to-camera
    (x_cam = R X + t); observations: (n, 2) pixels; threshold_px: a number or one per view;
    relaxation: "auto", "t", "tf", "rt" or "rtf"; cheirality: a view is an inlier only if the
    point is in front of its camera (False: the paper's TLS, no depth test).  Result: point,
    inliers, cost, lower_bound, gap, certified, relaxation_used, eigenvalues, errors_px...
    """
    if isinstance(cameras, (str, bytes)) or not isinstance(cameras, Sequence):
        raise ValueError("cameras must be a list of {K, R, t} dicts or (K, R, t) tuples")
    cams = [_camera(c, i) for i, c in enumerate(cameras)]
    obs = _points(observations, "observations", 2)
    if len(obs) != len(cams):
        raise ValueError(f"observations must have one row per camera ({len(obs)} != {len(cams)})")
    if np.ndim(threshold_px) == 0:
        th: Any = _scalar(threshold_px, "threshold_px")
    else:
        th = _rows(_array(threshold_px, "threshold_px", (len(cams),)))
    if relaxation not in ("auto", "t", "tf", "rt", "rtf"):
        raise ValueError(f'relaxation must be one of "auto", "t", "tf", "rt", "rtf", got {relaxation!r}')
    if not isinstance(cheirality, (bool, np.bool_)):
        raise ValueError(f"cheirality must be True or False, got {cheirality!r}")
    problem = {"kind": "triangulation", "cameras": cams, "observations": _rows(obs),
               "threshold_px": th, "relaxation": relaxation, "cheirality": bool(cheirality)}
    return _solve(problem, time_limit=time_limit, threads=threads, seed=seed,
                  export_sdpa=export_sdpa)


# ---------------------------------------------------------------------------------------------
# SDP


def _blocks(M: Any, name: str) -> list[np.ndarray]:
    """A block-diagonal matrix: one 2-D array (a single PSD block) or a list of blocks, each a
    square 2-D array (PSD block) or a 1-D array (nonnegative / diagonal block)."""
    if isinstance(M, np.ndarray) or (isinstance(M, Sequence) and M and
                                     all(_is_number_like(v) for v in _flat_first(M))):
        parts = [M]
    elif isinstance(M, Sequence):
        parts = list(M)
    else:
        raise ValueError(f"{name} must be an array or a list of blocks")
    out = []
    for k, b in enumerate(parts):
        try:
            a = np.asarray(b, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{name} block {k} must be a numeric array: {e}") from None
        where = f"{name} block {k}"
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{where} must be finite")
        if a.ndim == 2:
            if a.shape[0] != a.shape[1]:
                raise ValueError(f"{where} must be square, got {a.shape}")
            if not np.allclose(a, a.T, rtol=1e-12, atol=1e-12 * max(1.0, float(np.abs(a).max(initial=0)))):
                raise ValueError(f"{where} must be symmetric")
        elif a.ndim != 1:
            raise ValueError(f"{where} must be a square matrix or a vector, got shape {a.shape}")
        out.append(np.ascontiguousarray(a))
    return out


def _is_number_like(v: Any) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def _flat_first(M: Sequence) -> list:
    """The scalars of M's first row when M is a plain (nested) list of numbers, else []."""
    first = M[0]
    if _is_number_like(first):
        return [first]
    if isinstance(first, Sequence) and first and all(_is_number_like(v) for v in first):
        return list(first)
    return [None]


def _cones(blocks: list[np.ndarray]) -> list[tuple[str, int]]:
    return [("psd" if b.ndim == 2 else "nonnegative", int(b.shape[0])) for b in blocks]


def _same_structure(blocks: list[np.ndarray], ref: list[np.ndarray], name: str) -> None:
    if len(blocks) != len(ref) or any(a.shape != b.shape for a, b in zip(blocks, ref)):
        raise ValueError(f"{name} must have the block structure "
                         f"{[b.shape for b in ref]}, got {[b.shape for b in blocks]}")


def solve_sdp(problem: str | os.PathLike | None = None, *, C=None, A=None, b=None, c=None,
              F=None, max_iter: int = 100, time_limit: float = 0.0, tol_gap: float = 1e-8,
              tol_feas: float = 1e-8, verbose: bool = False, threads: int = 0) -> Result:
    """Solves an SDP with certigeo's interior-point solver and verifies the certificate.

    Three ways to give the problem (docs/sdp.md for the conventions):

    - ``solve_sdp("file.dat-s")``: an SDPA sparse file, as ``certigeo sdp FILE --json``.
    - ``solve_sdp(C=C, A=[A1, ..., Am], b=b)``: the standard form
      min <C, X> s.t. <A_k, X> = b_k, X >= 0.  ``objective`` is min <C, X>
      (= -primal_objective, the SDPA-convention fields are kept as they are).
    - ``solve_sdp(c=c, F=[F0, F1, ..., Fm])``: SDPA's form min c'y s.t. sum_i y_i F_i - F0 >= 0
      (the file's convention); ``objective`` = primal_objective.

    A matrix is one symmetric 2-D array (one PSD block) or a list of blocks: square arrays for
    PSD blocks, 1-D arrays for nonnegative (SDPA "diagonal") blocks.  The Result has every field
    of ``certigeo sdp --json`` (status, primal_objective, dual_objective, gap_rel, residuals,
    min eigenvalues, safe bounds, certificate_verified...) plus ``y``, ``X`` and ``Z`` (lists of
    blocks) and ``objective``.  ``certified`` is True iff the certificate verified.

    ``threads``: threads for a large solve (Schur system of order >= 1000 or a PSD block of
    order >= 300; docs/sdp.md, Threads): 0 = all cores, 1 = the calling thread only.
    """
    if not isinstance(max_iter, (int, np.integer)) or max_iter <= 0:
        raise ValueError(f"max_iter must be a positive integer, got {max_iter!r}")
    if not isinstance(threads, (int, np.integer)) or isinstance(threads, bool) or threads < 0:
        raise ValueError(f"threads must be a non-negative integer, got {threads!r}")
    settings = {"max_iter": int(max_iter), "time_limit_s": _scalar(time_limit, "time_limit"),
                "tol_gap_rel": _scalar(tol_gap, "tol_gap", positive=True),
                "tol_feas": _scalar(tol_feas, "tol_feas", positive=True),
                "verbose": bool(verbose), "threads": int(threads)}
    standard = C is not None or A is not None or b is not None
    sdpa = c is not None or F is not None
    if sum([problem is not None, standard, sdpa]) != 1:
        raise ValueError("give exactly one of: an SDPA file path, (C, A, b), or (c, F)")
    sign = 1.0
    if problem is not None:
        if not isinstance(problem, (str, os.PathLike)):
            raise ValueError("problem must be the path of an SDPA sparse file (.dat-s)")
        outcome, result_json, error, arrays = _core.solve_sdpa_file(os.fspath(problem), **settings)
    else:
        if standard:
            if C is None or A is None or b is None:
                raise ValueError("the standard form needs C, A and b")
            A0 = [-blk for blk in _blocks(C, "C")]   # SDPA's F0 = -C (sdp/builders.h)
            mats = [_blocks(Ak, f"A[{k}]") for k, Ak in enumerate(_matrix_list(A, "A"))]
            vec = _array(b, "b", (len(mats),))
            sign = -1.0
        else:
            if c is None or F is None:
                raise ValueError("the SDPA form needs c and F = [F0, F1, ..., Fm]")
            Fs = _matrix_list(F, "F")
            if len(Fs) < 1:
                raise ValueError("F must hold at least F0")
            A0 = _blocks(Fs[0], "F[0]")
            mats = [_blocks(Fi, f"F[{i + 1}]") for i, Fi in enumerate(Fs[1:])]
            vec = _array(c, "c", (len(mats),))
        for k, m in enumerate(mats):
            _same_structure(m, A0, f"constraint matrix {k + 1}")
        outcome, result_json, error, arrays = _core.solve_conic(
            _cones(A0), vec, A0, mats, **settings)
    if outcome == "bad_input":
        raise ValueError(error or "invalid SDP")
    data = json.loads(arrays) if arrays else {}
    extra: dict = {}
    for key in ("X", "Z"):
        extra[key] = [np.asarray(blk, dtype=np.float64) for blk in data.get(key, [])]
    extra["y"] = np.asarray(data.get("y", []), dtype=np.float64)
    res = json.loads(result_json)
    po = res.get("primal_objective")
    extra["objective"] = float("nan") if po is None else sign * po
    return Result(outcome, result_json, extra)


def _matrix_list(M: Any, name: str) -> list:
    if isinstance(M, np.ndarray):
        if M.ndim == 3:
            return list(M)
        raise ValueError(f"{name} must be a list of matrices (or a 3-D array)")
    if not isinstance(M, Sequence):
        raise ValueError(f"{name} must be a list of matrices")
    return list(M)
