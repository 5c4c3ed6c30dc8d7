"""Property-based tests (hypothesis) of the readers of untrusted files (issue 18).

Random mutations of a valid hbcont HDF5 file -- attributes set to random values (numbers,
strings, bytes that are not UTF-8, arrays, deep JSON), datasets replaced by random dtypes and
shapes or compressed fill value, members deleted, replaced by groups, soft links (dangling,
looping) or external links -- and random study files (grid values, nesting, bytes that are
not UTF-8).  Invariant: ``hbcont info`` / ``info --json`` / ``hbcont.load_all`` / study
parsing end with exit 0 or 2 (``InputError``), one line, no traceback, in bounded time.

Bounded for CI (fixed example counts, ``derandomize=True``); ``HBCONT_FUZZ_SCALE=334`` runs
the long mode (about 10 000 examples per surface, docs/errors.md).
"""
from __future__ import annotations

import os
import shutil
import time

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
import h5py  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import hbcont  # noqa: E402
from _attack import DUFFING, DUFFING_TOML, assert_error, run_cli  # noqa: E402

SCALE = max(1, int(os.environ.get("HBCONT_FUZZ_SCALE", "1")))
N_HDF5 = 30 * SCALE
N_STUDY = 30 * SCALE
SETTINGS = settings(deadline=None, derandomize=True, database=None, suppress_health_check=list(HealthCheck))
#: seconds one read of a mutated file may take
READ_SECONDS = 10.0

B = "branches/continuation"
MEMBERS = [f"{B}/{k}" for k in ("omega", "coefficients", "amplitude", "stable", "multipliers", "folds",
                                "folds/index", "folds/status", "bifurcations/kind")] + ["branches", B]
ATTRS = [(B, k) for k in ("termination", "harmonics", "json_attrs", "config", "message", "Omega0", "stability",
                          "name", "kind")] + [("/", k) for k in ("schema_version", "config", "hbcont_version")]

values = st.one_of(st.integers(-2 ** 62, 2 ** 62), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
                   st.text(max_size=40), st.binary(max_size=20).map(np.bytes_),
                   st.lists(st.integers(0, 9), min_size=0, max_size=4).map(np.array),
                   st.integers(1, 200).map(lambda d: "[" * d + "]" * d),
                   st.sampled_from(['{"counters": {"last_ds": "abc"}}', '{"options": {"max_steps": 1e12}}',
                                    '{"counters": {"piece_starts": [0, 99999]}}', "{}", "null", "nan"]))
dtypes = st.sampled_from(["f8", "i4", "u1", "c16", "S5", "bool", "f2"])
shapes = st.lists(st.integers(0, 120), min_size=0, max_size=3).map(tuple)
mutation = st.one_of(
    st.tuples(st.just("attr"), st.sampled_from(ATTRS), values),
    st.tuples(st.just("dataset"), st.sampled_from(MEMBERS), st.tuples(dtypes, shapes, st.booleans())),
    st.tuples(st.just("delete"), st.sampled_from(MEMBERS), st.none()),
    st.tuples(st.just("group"), st.sampled_from(MEMBERS), st.none()),
    st.tuples(st.just("soft"), st.sampled_from(MEMBERS), st.sampled_from(MEMBERS + ["/nowhere", "/"])),
    st.tuples(st.just("external"), st.sampled_from(MEMBERS), st.sampled_from(["/etc/passwd", "/nonexistent.h5"])),
    st.tuples(st.just("bomb"), st.sampled_from(MEMBERS), st.integers(6, 11)),
)


def _apply(f, kind, where, arg):
    if kind == "attr":
        (group, name), value = where, arg
        f[group].attrs[name] = value
        return
    if where in f or kind != "dataset":
        if where not in f and kind in ("delete", "group", "soft", "external", "bomb"):
            pass
        elif where in f:
            del f[where]
    parent = where.rpartition("/")[0] or "/"
    if parent not in f:
        return
    if kind == "dataset":
        dtype, shape, chunked = arg
        f.create_dataset(where, shape=shape, dtype=dtype, chunks=True if (chunked and shape and all(shape)) else None)
    elif kind == "group":
        f.create_group(where)
    elif kind == "soft":
        f[where] = h5py.SoftLink(arg)
    elif kind == "external":
        f[where] = h5py.ExternalLink(arg, "/x")
    elif kind == "bomb":
        f.create_dataset(where, shape=(10 ** arg,), dtype="f8", chunks=(10 ** 5,), compression="gzip")


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    hbcont.save(hbcont.trace(DUFFING, harmonics=1), root / "good.h5")
    return root


@settings(SETTINGS, max_examples=N_HDF5)
@given(st.lists(mutation, min_size=1, max_size=3))
def test_mutated_hdf5_files_exit_0_or_2(capsys, good, mutations):
    p = good / "mutated.h5"
    shutil.copy(good / "good.h5", p)
    try:
        with h5py.File(p, "r+") as f:
            for m in mutations:
                _apply(f, *m)
    except (ValueError, TypeError, KeyError, OSError, OverflowError, RuntimeError):
        hypothesis.assume(False)     # h5py cannot write this mutation: nothing to read
    for argv in (["info", p], ["info", "--json", p]):
        t0 = time.monotonic()
        rc, out, err = run_cli(capsys, *argv)
        assert time.monotonic() - t0 < READ_SECONDS, f"{argv} took {time.monotonic() - t0:.1f} s"
        if rc != 0:
            assert_error((rc, out, err), 2)
    try:
        hbcont.load_all(p)
    except hbcont.InputError as exc:
        assert "\n" not in str(exc)


study_values = st.one_of(st.floats(-1e3, 1e3, allow_nan=False), st.integers(-5, 5), st.text(max_size=5),
                         st.booleans())
study_text = st.one_of(
    st.lists(study_values, min_size=1, max_size=4).map(
        lambda vs: '[study]\n[study.grid]\n"duffing.force" = [' + ", ".join(
            repr(v).lower() if isinstance(v, bool) else (f'"{v}"' if isinstance(v, str) else repr(v)) for v in vs)
        + "]\n"),
    st.integers(1, 3000).map(lambda d: '[study]\n[study.grid]\n"duffing.force" = ' + "[" * d + "0.1" + "]" * d + "\n"),
    st.binary(max_size=60).map(lambda b: "[study]\n" + b.decode("latin-1")),
)


@settings(SETTINGS, max_examples=N_STUDY)
@given(study_text)
def test_random_study_files_parse_or_raise_input_error(tmp_path_factory, body):
    from hbcont.parametric.spec import parse_study
    p = tmp_path_factory.getbasetemp() / "fuzz_study.toml"
    p.write_bytes((DUFFING_TOML + body).encode("utf-8", "surrogateescape"))
    try:
        parse_study(p)
    except hbcont.InputError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 800
