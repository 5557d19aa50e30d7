"""certigeo.solve_sdp: SDPLIB files (as `certigeo sdp FILE --json`) and NumPy problems."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import certigeo
from conftest import DATA, cli_or_skip, run_cli

SDPLIB = DATA / "sdplib"


def sdplib_optimum(name: str) -> float:
    with open(SDPLIB / "optimal_values.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["problem"] == name:
                return float(row["opt_value_sdpa"])
    raise KeyError(name)


def test_control1_certified_at_the_published_optimum():
    r = certigeo.solve_sdp(SDPLIB / "control1.dat-s")
    assert r.certified and r.certificate_verified is True
    assert r.status == "solved"
    assert r.primal_objective == pytest.approx(sdplib_optimum("control1"), rel=1e-6)
    assert r.objective == r.primal_objective
    assert r.gap_rel < 1e-7
    assert r.safe_upper_bound >= r.primal_objective - 1e-9
    # control1's final y is on the boundary of K within rounding: an earlier iterate proves it.
    assert r["safe_upper_bound_witness"] == "earlier_iterate"
    assert r.num_blocks == 2 and r.num_vars == 21
    assert len(r.X) == 2 and r.X[0].shape == (10, 10) and r.X[1].shape == (5, 5)
    assert r.y.shape == (21,)
    for X in r.X:
        assert np.linalg.eigvalsh(X).min() > -1e-8


def test_control1_equal_to_cli():
    cli_or_skip()
    r = certigeo.solve_sdp(str(SDPLIB / "control1.dat-s"))
    code, cli = run_cli("sdp", str(SDPLIB / "control1.dat-s"))
    assert code == r.exit_code == 0
    assert set(cli) == set(r.to_dict())
    for key in ("status", "iterations", "certificate_verified", "num_vars", "num_blocks"):
        assert cli[key] == r[key], key
    for key in ("primal_objective", "dual_objective", "gap_rel"):
        assert r[key] == pytest.approx(cli[key], rel=1e-9, abs=1e-14), key


def test_infeasible_file_is_certified_infeasible():
    r = certigeo.solve_sdp(SDPLIB / "infp1.dat-s")
    assert r.status == "primal_infeasible"
    assert r.certified


def test_standard_form_min_eigenvalue():
    # min <C, X> s.t. tr X = 1, X psd  =  lambda_min(C), X = v v'.
    rng = np.random.default_rng(3)
    B = rng.standard_normal((5, 5))
    C = B + B.T
    r = certigeo.solve_sdp(C=C, A=[np.eye(5)], b=[1.0])
    w, V = np.linalg.eigh(C)
    assert r.certified
    assert r.objective == pytest.approx(w[0], abs=1e-6)
    assert r.primal_objective == pytest.approx(-w[0], abs=1e-6)  # SDPA sign, docs/sdp.md
    v = V[:, 0]
    np.testing.assert_allclose(r.X[0], np.outer(v, v), atol=1e-4)


def test_sdpa_form_and_mixed_blocks():
    # max lambda s.t. C - lambda I >= 0 and lambda <= 10 (a diagonal block), written in SDPA's
    # form min c'y s.t. y F1 - F0 >= 0 with y = -lambda.
    C = np.diag([3.0, 1.0, 2.0])
    F0 = [-C, np.array([-10.0])]
    F1 = [-np.eye(3), np.array([-1.0])]
    r = certigeo.solve_sdp(c=[-1.0], F=[F0, F1])
    assert r.certified
    assert r.y[0] == pytest.approx(1.0, abs=1e-6)        # y = lambda_min = 1
    assert r.objective == pytest.approx(-1.0, abs=1e-6)
    assert r.X[1].shape == (1,) and r.X[0].shape == (3, 3)


@pytest.mark.parametrize("kwargs, message", [
    (dict(), "exactly one"),
    (dict(C=np.eye(2), A=[np.eye(2)]), "needs C, A and b"),
    (dict(C=np.ones((2, 3)), A=[np.eye(2)], b=[1.0]), "square"),
    (dict(C=np.array([[0.0, 1.0], [0.0, 0.0]]), A=[np.eye(2)], b=[1.0]), "symmetric"),
    (dict(C=np.eye(2), A=[np.eye(3)], b=[1.0]), "block structure"),
    (dict(C=np.eye(2), A=[np.eye(2)], b=[1.0, 2.0]), r"b must have shape"),
    (dict(C=np.eye(2) * np.nan, A=[np.eye(2)], b=[1.0]), "finite"),
    (dict(c=[1.0], F=[np.eye(2)]), "c must have shape"),
    (dict(problem=SDPLIB / "control1.dat-s", max_iter=0), "max_iter"),
    (dict(problem=SDPLIB / "control1.dat-s", threads=-1), "threads"),
])
def test_sdp_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        certigeo.solve_sdp(**kwargs)


def test_bad_sdpa_file_names_the_file(tmp_path):
    bad = tmp_path / "bad.dat-s"
    bad.write_text("2\n1\n2\n1.0 x\n")
    with pytest.raises(ValueError, match="bad.dat-s"):
        certigeo.solve_sdp(bad)
    with pytest.raises(ValueError):
        certigeo.solve_sdp(tmp_path / "missing.dat-s")


def test_blas_kernels_report():
    k = certigeo.blas_kernels()
    assert set(k) == {"core", "suggested_openblas_coretype"}
    assert isinstance(k["core"], str) and isinstance(k["suggested_openblas_coretype"], str)
    # A suggestion is made only for OpenBLAS's generic fallback, and names a real kernel set.
    if k["suggested_openblas_coretype"]:
        assert k["core"] == "Prescott"
        assert k["suggested_openblas_coretype"] in ("Haswell", "SkylakeX")


def test_threads_argument_reaches_the_solver():
    # theta1 starts no thread (its Schur system is small): any count gives the same bits.
    one = certigeo.solve_sdp(SDPLIB / "theta1.dat-s", threads=1)
    two = certigeo.solve_sdp(SDPLIB / "theta1.dat-s", threads=2)
    assert one.certified and two.certified
    assert one.primal_objective == two.primal_objective
