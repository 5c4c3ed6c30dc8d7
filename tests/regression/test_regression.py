"""Regression tier: the benchmark branches recomputed and compared with the stored references.

Every per-point array, every special-point table and the termination of every branch must
equal ``data/<case>.h5`` to 1e-12 relative to the array's largest entry (multipliers and
other complex arrays likewise; NaN padding must sit in the same places).  The references
were written by ``generate.py`` from the library before the architecture change of
issue 12, so this test is what proves that change left the results alone.

Arrays added to every branch after the references were written (:data:`NEW_ARRAYS`) may be
absent from them; every array a reference holds must still be there and equal.
"""
from __future__ import annotations

import numpy as np
import pytest

import hbcont

from .cases import CASES
from pathlib import Path

DATA = Path(__file__).resolve().parent / "data"
RTOL = 1e-12
HEAVY = {"pq_p2_q0.5", "ship_q2_h1", "pq_p0.5_q0.5", "pq_p0.5_q2", "pq_p1_q0.5"}
#: per-point arrays newer than the references: the peaks over the period (issue 19, docs/hdf5.md)
NEW_ARRAYS = {"P_e_peak", "P_a_peak", "e_k_peak", "force_peak"}


def assert_close(name, got, ref):
    got, ref = np.asarray(got), np.asarray(ref)
    assert got.shape == ref.shape, f"{name}: shape {got.shape} != reference {ref.shape}"
    if ref.dtype == object or ref.dtype.kind in "USb" or got.dtype == object:
        assert [str(v) for v in got.ravel()] == [str(v) for v in ref.ravel()], name
        return
    nan_got, nan_ref = np.isnan(got), np.isnan(ref)
    assert np.array_equal(nan_got, nan_ref), f"{name}: NaN pattern differs"
    if not ref.size or nan_ref.all():
        return
    scale = float(np.max(np.abs(ref[~nan_ref])))
    err = float(np.max(np.abs(got[~nan_got] - ref[~nan_ref])))
    assert err <= RTOL * max(scale, np.finfo(float).tiny), f"{name}: max difference {err:.3e} (scale {scale:.3e})"


def compare_branch(where, got, ref):
    assert got.kind == ref.kind, where
    assert str(got.termination) == str(ref.termination), f"{where}: termination"
    assert len(got) == len(ref), f"{where}: {len(got)} points, reference {len(ref)}"
    assert_close(f"{where}/omega", got.omega, ref.omega)
    assert_close(f"{where}/coefficients", got.coefficients, ref.coefficients)
    extra = set(got.arrays) - set(ref.arrays) - NEW_ARRAYS
    assert set(ref.arrays) <= set(got.arrays) and not extra, \
        f"{where}: arrays {sorted(got.arrays)} != {sorted(ref.arrays)} (+ new {sorted(NEW_ARRAYS)})"
    for k, v in ref.arrays.items():
        assert_close(f"{where}/{k}", got.arrays[k], v)
    for t in ("folds", "bifurcations", "jumps", "cusps"):
        gt, rt = getattr(got, t), getattr(ref, t)
        assert len(gt) == len(rt), f"{where}/{t}: {len(gt)} rows, reference {len(rt)}"
        for col, v in rt.columns.items():
            assert_close(f"{where}/{t}/{col}", gt.columns[col], v)


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c in HEAVY else c for c in CASES])
def test_case_unchanged(case):
    ref = hbcont.load_all(DATA / f"{case}.h5")
    got = CASES[case]()
    assert list(got) == list(ref)
    for name, b in ref.items():
        compare_branch(f"{case}/{name}", got[name], b)
