"""HDF5 storage (design.md section 4.3): exact round trip, append, provenance, bad files."""
from __future__ import annotations

import datetime as dt
import tomllib

import h5py
import numpy as np
import pytest

import hbcont
from hbcont.errors import FileFormatError

REQUIRED_DATASETS = ("omega", "coefficients", "amplitude", "peak", "E_k", "P_in", "P_a")
REQUIRED_ATTRS = ("kind", "harmonics", "p", "q", "Omega0", "power_scale")


def _assert_same_value(a, b, where):
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for k in a:
            _assert_same_value(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, (list, tuple, np.ndarray)):
        np.testing.assert_array_equal(np.asarray(b), np.asarray(a), err_msg=where)
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"
        if isinstance(a, str):
            assert isinstance(b, str), f"{where}: {b!r} is not a string"


def assert_same_branch(orig, got):
    assert got.name == orig.name and got.kind == orig.kind
    np.testing.assert_array_equal(got.omega, orig.omega)
    np.testing.assert_array_equal(got.coefficients, orig.coefficients)
    assert got.coefficients.dtype == orig.coefficients.dtype
    stored = {k for k, v in orig.arrays.items() if v is not None}
    assert set(got.arrays) == stored
    for k in stored:
        np.testing.assert_array_equal(got.arrays[k], orig.arrays[k], err_msg=f"dataset {k}")
    assert set(got.attrs) == set(orig.attrs), (set(got.attrs) ^ set(orig.attrs))
    for k, v in orig.attrs.items():
        _assert_same_value(v, got.attrs[k], f"attrs[{k!r}]")
    for t in ("folds", "bifurcations", "jumps"):
        a, b = getattr(orig, t), getattr(got, t)
        assert set(a.columns) == set(b.columns), f"{t} columns"
        assert len(a) == len(b), f"{t} rows"
        for col, arr in a.columns.items():
            if arr.dtype == object:
                assert [str(x) for x in b.columns[col]] == [str(x) for x in arr], f"{t}.{col}"
            else:
                np.testing.assert_array_equal(b.columns[col], arr, err_msg=f"{t}.{col}")


def test_round_trip_with_jumps(rigid_q2_sweeps, tmp_path):
    up = rigid_q2_sweeps["up"]
    assert len(up.jumps) == 1                                  # the test needs a non-empty table
    path = tmp_path / "sweep.h5"
    hbcont.save(up, path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep.h5"], "temporary files left behind"
    assert_same_branch(up, hbcont.load(path))
    assert_same_branch(up, hbcont.load_all(path)["sweep-up"])


def test_append_keeps_both(rigid_q2_sweeps, tmp_path):
    up, down = rigid_q2_sweeps["up"], rigid_q2_sweeps["down"]
    path = tmp_path / "both.h5"
    hbcont.save(up, path)
    hbcont.save(down, path, append=True)
    everything = hbcont.load_all(path)
    assert sorted(everything) == ["sweep-down", "sweep-up"]
    assert_same_branch(up, everything["sweep-up"])
    assert_same_branch(down, everything["sweep-down"])
    assert_same_branch(down, hbcont.load(path, "sweep-down"))
    with pytest.raises(hbcont.InputError):
        hbcont.load(path, "no-such-branch")
    # saving again under the same name replaces, not duplicates
    hbcont.save(up, path, append=True)
    assert sorted(hbcont.load_all(path)) == ["sweep-down", "sweep-up"]
    # without append the file is replaced
    hbcont.save(down, path)
    assert list(hbcont.load_all(path)) == ["sweep-down"]


def test_file_layout_and_root_attributes(rigid_q2_sweeps, rigid_q2_config, tmp_path):
    up = rigid_q2_sweeps["up"]
    path = tmp_path / "layout.h5"
    before = dt.datetime.now(dt.timezone.utc).replace(microsecond=0)
    hbcont.save(up, path)
    with h5py.File(path, "r") as f:
        assert f.attrs["hbcont_version"] == hbcont.__version__
        assert int(f.attrs["schema_version"]) >= 1
        created = dt.datetime.fromisoformat(str(f.attrs["created"]))
        assert created.tzinfo is not None
        assert before - dt.timedelta(seconds=1) <= created <= dt.datetime.now(dt.timezone.utc)
        # the provenance config is the TOML that produced the branch
        assert tomllib.loads(str(f.attrs["config"])) == rigid_q2_config
        g = f["branches"]["sweep-up"]
        for name in REQUIRED_DATASETS:
            assert name in g and g[name].shape[0] == len(up), name
        for name in REQUIRED_ATTRS:
            assert name in g.attrs, name
        assert g.attrs["kind"] == "sweep-up"
        assert g.attrs["harmonics"] == 1 and g.attrs["q"] == 2.0 and g.attrs["p"] == 1.0

        def no_pickles(name, obj):
            if isinstance(obj, h5py.Dataset):
                dtype = obj.dtype
                assert dtype.kind in "fiubc" or h5py.check_string_dtype(dtype) is not None, (name, dtype)

        f.visititems(no_pickles)


@pytest.mark.parametrize("kind", ["plain-hdf5", "text", "missing", "empty-hdf5-with-branches-only", "future-schema"])
def test_bad_files_raise_file_format_error(tmp_path, kind, rigid_q2_sweeps):
    path = tmp_path / "bad.h5"
    if kind == "plain-hdf5":
        with h5py.File(path, "w") as f:
            f["data"] = np.arange(3.0)
            f.attrs["something"] = "else"
    elif kind == "text":
        path.write_text("omega,amplitude\n0.1,0.2\n", encoding="utf-8")
    elif kind == "empty-hdf5-with-branches-only":
        with h5py.File(path, "w") as f:
            f.create_group("branches")
    elif kind == "future-schema":
        hbcont.save(rigid_q2_sweeps["up"], path)
        with h5py.File(path, "r+") as f:
            f.attrs["schema_version"] = 999
    for reader in (hbcont.load, hbcont.load_all):
        with pytest.raises(FileFormatError) as info:
            reader(path)
        assert isinstance(info.value, hbcont.InputError)
        assert "\n" not in str(info.value)


def test_bad_branch_name(rigid_q2_sweeps, tmp_path):
    up = rigid_q2_sweeps["up"]
    with pytest.raises(hbcont.InputError):
        hbcont.save({"a/b": up}, tmp_path / "x.h5")
    assert not (tmp_path / "x.h5").exists()


def test_append_to_a_foreign_file_keeps_it(rigid_q2_sweeps, tmp_path):
    """Appending to a non-hbcont file is refused and leaves the file untouched."""
    path = tmp_path / "foreign.h5"
    path.write_bytes(b"not hdf5 at all")
    with pytest.raises(FileFormatError):
        hbcont.save(rigid_q2_sweeps["up"], path, append=True)
    assert path.read_bytes() == b"not hdf5 at all"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["foreign.h5"]
