"""Issue 18, classes 1 and 5: writing files, and untrusted HDF5 files.

Each test re-runs an attack of the issue's description:

* writing: symlinks planted at the old predictable temporary names, concurrent writers of one
  output, unusable output locations (a folder that is not writable, a path under a regular
  file, a folder named like the output, a FIFO) -- refused with exit 2 *before* computing;
* reading: array-valued attributes, dangling and self-looping soft links, external links
  (to /etc/passwd, to a missing file, to another hbcont file), compound / vlen / string /
  2-D per-point datasets, a table as a dataset, a column as a group, non-UTF-8 strings,
  deeply nested ``json_attrs``, tampered resume data and stored options, tampered study
  attributes, and memory bombs (a chunked empty dataset of GBs, a declared (1e11,) shape,
  a gzip bomb): every command (``info``, ``info --json``, ``plot``, ``trace --resume``)
  answers exit 2 ``not a valid hbcont file`` in bounded time and memory, never a
  traceback and never data from another file.
"""
from __future__ import annotations

import json
import os
import resource
import shutil
import stat
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import hbcont
from _attack import DUFFING, DUFFING_TOML, assert_error, run_cli

B = "branches/continuation"


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A complete Duffing continuation with stability (a file to break), and its config."""
    root = tmp_path_factory.mktemp("good")
    cfg = root / "duffing.toml"
    cfg.write_text(DUFFING_TOML)
    hbcont.save(hbcont.trace(DUFFING), root / "good.h5")
    return root


@pytest.fixture
def cli(capsys):
    return lambda *argv: run_cli(capsys, *argv)


# ====================================================================== 1. writing files


def test_planted_symlinks_at_temporary_names_are_not_followed(good, tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    out = tmp_path / "out.h5"
    for pid in range(os.getpid() - 5, os.getpid() + 200):   # the old name: .<out>.tmp-<pid>
        os.symlink(victim, tmp_path / f".out.h5.tmp-{pid}")
    hbcont.save(hbcont.load(good / "good.h5"), out)
    assert victim.read_text() == "precious\n"
    assert out.is_file() and not out.is_symlink() and len(hbcont.load(out)) > 10
    assert stat.S_IMODE(out.stat().st_mode) & 0o044 == 0o644 & ~_umask() & 0o044   # as open() would create it


def _umask():
    m = os.umask(0)
    os.umask(m)
    return m


def test_concurrent_writers_of_one_output_keep_every_branch(good, tmp_path):
    out = tmp_path / "shared.h5"
    code = ("import sys, hbcont; b = hbcont.load(sys.argv[1]); b.name = sys.argv[3]; "
            "hbcont.save(b, sys.argv[2], append=True)")
    env = dict(os.environ)
    names = [f"writer{i}" for i in range(3)]
    procs = [subprocess.Popen([sys.executable, "-c", code, good / "good.h5", out, n], env=env,
                              stderr=subprocess.PIPE, text=True) for n in names]
    errs = [p.communicate(timeout=120)[1] for p in procs]
    assert [p.returncode for p in procs] == [0] * 3, errs
    assert sorted(hbcont.load_all(out)) == names


@pytest.mark.parametrize("where", ["folder-not-writable", "under-a-file", "folder-named-like-output", "fifo",
                                   "dangling-symlink-folder"])
def test_unusable_output_is_refused_before_computing(cli, good, tmp_path, where, monkeypatch):
    import hbcont.analyses.trace as tr

    def no_computation(*a, **k):
        raise AssertionError("computed before checking the output")

    monkeypatch.setattr(tr, "continuation_branch", no_computation)
    if where == "folder-not-writable" and os.geteuid() == 0:
        pytest.skip("root writes anywhere")
    for argv in (["trace", good / "duffing.toml", "-o", _unusable(tmp_path / "t", where, ".h5")],
                 ["plot", good / "good.h5", "-o", _unusable(tmp_path / "p", where, ".png")]):
        line = assert_error(cli(*argv), 2)
        assert "no such file" not in line.lower() or where != "fifo", line


def _unusable(root: Path, where: str, suffix: str) -> Path:
    root.mkdir()
    out = root / f"out{suffix}"
    if where == "folder-not-writable":
        (root / "ro").mkdir(mode=0o500)
        return root / "ro" / out.name
    if where == "under-a-file":
        (root / "plain").write_text("x")
        return root / "plain" / out.name
    if where == "folder-named-like-output":
        out.mkdir()
    elif where == "fifo":
        os.mkfifo(out)
    else:
        os.symlink(root / "missing", root / "link")
        return root / "link" / out.name
    return out


# ====================================================================== 5. untrusted HDF5


def _replace(f, path, make):
    del f[path]
    make(f, path)


def _soft(target):
    return lambda f, p: f.__setitem__(p, h5py.SoftLink(target))


def _external(file, target):
    return lambda f, p: f.__setitem__(p, h5py.ExternalLink(str(file), target))


def _data(value, **kw):
    return lambda f, p: f.create_dataset(p, data=value, **kw)


def _empty(shape, **kw):
    return lambda f, p: f.create_dataset(p, shape=shape, dtype="f8", **kw)


_N = 200   # more rows than the good file has points; reshaped per attack below


def attacks(other):
    """name -> function(h5py.File) that breaks a copy of the good file (``other``: another hbcont file)."""
    cmp = np.zeros(3, dtype=[("a", "f8"), ("b", "i4")])
    vlen = h5py.vlen_dtype(np.dtype("f8"))
    return {
        "array-attribute": lambda f: f[B].attrs.__setitem__("harmonics", np.arange(3)),
        "array-termination": lambda f: f[B].attrs.__setitem__("termination", np.array(["a", "b"], dtype="S")),
        "dangling-soft-link": lambda f: _replace(f, f"{B}/omega", _soft("/nowhere")),
        "self-soft-link": lambda f: _replace(f, f"{B}/omega", _soft(f"/{B}/omega")),
        "external-etc-passwd": lambda f: _replace(f, f"{B}/omega", _external("/etc/passwd", "/x")),
        "external-missing-file": lambda f: _replace(f, f"{B}/omega", _external("/nonexistent.h5", "/x")),
        "external-omega-of-another-file": lambda f: _replace(f, f"{B}/omega", _external(other, f"/{B}/omega")),
        "external-branches": lambda f: _replace(f, "branches", _external(other, "/branches")),
        "compound-omega": lambda f: _replace(f, f"{B}/omega", _data(np.resize(cmp, len(f[B]["amplitude"])))),
        "vlen-omega": lambda f: _replace(f, f"{B}/omega", lambda g, p: g.create_dataset(
            p, shape=(len(g[B]["amplitude"]),), dtype=vlen)),
        "string-omega": lambda f: _replace(f, f"{B}/omega", _data(np.array(["x"] * len(f[B]["amplitude"]),
                                                                              dtype="S3"))),
        "2d-omega": lambda f: _replace(f, f"{B}/omega", _data(np.zeros((len(f[B]["amplitude"]), 2)))),
        "folds-a-dataset": lambda f: _replace(f, f"{B}/folds", _data(np.zeros(3))),
        "column-a-group": lambda f: _replace(f, f"{B}/amplitude", lambda g, p: g.create_group(p)),
        "non-utf8-message": lambda f: f[B].attrs.__setitem__("message", np.bytes_(b"\xff\xfe bad")),
        "deep-json-attrs": lambda f: f[B].attrs.__setitem__("json_attrs", "[" * 100_000 + "]" * 100_000),
        "huge-json-attrs": lambda f: f[B].attrs.__setitem__("json_attrs", json.dumps({"k": "x" * 20_000_000})),
        "last-ds-abc": lambda f: f[B].attrs.__setitem__("json_attrs", json.dumps({"counters": {"last_ds": "abc"}})),
        "config-an-int": lambda f: f[B].attrs.__setitem__("config", 5),
        "root-config-an-int": lambda f: f.attrs.__setitem__("config", 5),
        "chunked-empty-gigabytes": lambda f: _replace(f, f"{B}/coefficients", _empty(
            (len(f[B]["amplitude"]), 3_000_000), chunks=(1, 1000))),
        "declared-1e11-rows": lambda f: _replace(f, f"{B}/omega", _empty((10 ** 11,), chunks=(1000,))),
        "gzip-bomb": lambda f: _replace(f, f"{B}/coefficients", _data(
            np.zeros((1, 2_000_000)), maxshape=(None, 2_000_000), chunks=(1, 2_000_000), compression="gzip",
            compression_opts=1)) or f[f"{B}/coefficients"].resize(len(f[B]["amplitude"]), axis=0),
    }


@pytest.fixture(scope="module")
def broken(good, tmp_path_factory):
    root = tmp_path_factory.mktemp("broken")
    other = root / "other.h5"
    shutil.copy(good / "good.h5", other)
    with h5py.File(other, "r+") as f:
        f[f"{B}/omega"][...] += 1000.0   # recognisable if it is ever shown or copied
    out = {}
    for name, attack in attacks(other).items():
        p = root / f"{name}.h5"
        shutil.copy(good / "good.h5", p)
        with h5py.File(p, "r+") as f:
            attack(f)
        out[name] = p
    return out


COMMANDS = {"info": ["info", "{f}"], "info-json": ["info", "--json", "{f}"], "plot": ["plot", "{f}", "-o", "{d}/p.png"],
            "resume": ["trace", "--resume", "{f}", "-o", "{d}/r.h5"]}
BROKEN = list(attacks(Path("x")))


@pytest.mark.parametrize("command", list(COMMANDS))
def test_untrusted_hdf5_is_refused_in_bounded_time_and_memory(cli, good, broken, tmp_path, command):
    bad = []
    for name in BROKEN:
        argv = [a.format(f=broken[name], d=tmp_path, cfg=good / "duffing.toml") for a in COMMANDS[command]]
        rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        t0 = time.monotonic()
        rc, out, err = cli(*argv)
        seconds = time.monotonic() - t0
        grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) / 1024
        try:
            line = assert_error((rc, out, err), 2, "not a valid hbcont file")
        except AssertionError as exc:
            bad.append(f"{name}: {str(exc)[:300]}")
            continue
        if seconds > 10 or grown_mb > 300:
            bad.append(f"{name}: {seconds:.1f} s, {grown_mb:.0f} MB more RSS")
        assert "1000." not in out, f"{name}: data of another file shown"
        assert str(broken[name]) in line
    assert not bad, "\n".join(bad)
    assert not (tmp_path / "r.h5").exists() or "resume" != command


def test_tampered_stored_options_are_revalidated_on_resume(cli, good, tmp_path):
    p = tmp_path / "opts.h5"
    partial = hbcont.trace(DUFFING, stability=False, should_stop=iter([False] * 10 + [True] * 10 ** 6).__next__)
    hbcont.save(partial, p)
    with h5py.File(p, "r+") as f:
        extra = json.loads(f[B].attrs["json_attrs"])
        extra.setdefault("options", {})["max_steps"] = 1e12
        f[B].attrs["json_attrs"] = json.dumps(extra)
    assert_error(cli("trace", "--resume", p, "-o", tmp_path / "r.h5"), 2, "max_steps")
    with pytest.raises(hbcont.InputError, match="max_steps"):
        hbcont.resume(hbcont.load(p))


def test_info_on_2000_branches_is_quick(cli, good, tmp_path):
    src = hbcont.load(good / "good.h5")
    p = tmp_path / "many.h5"
    with h5py.File(good / "good.h5") as g, h5py.File(p, "w") as f:
        for k, v in g.attrs.items():
            f.attrs[k] = v
        grp = f.create_group("branches")
        for i in range(2000):
            g.copy(g[B], grp, name=f"b{i:04d}")
    del src
    t0 = time.monotonic()
    rc, out, err = cli("info", p)
    assert rc == 0, err
    assert out.count("branch 'continuation'") == 2000
    assert time.monotonic() - t0 < 20, "info on 2000 branches took longer than 20 s (55 s before)"


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    s = root / "s.toml"
    s.write_text(DUFFING_TOML + '[study]\nstability = false\n[study.grid]\n"duffing.force" = [0.1, 0.2]\n')
    out = root / "s.h5"
    res = hbcont.study(s, workers=1)
    from hbcont.io.study_file import save_study
    save_study(res, out)
    return s, out


STUDY_ATTACKS = {
    "seconds-fast": lambda f, c: f[c].attrs.__setitem__("seconds", "fast"),
    "status-an-array": lambda f, c: f[c].attrs.__setitem__("status", np.array([1, 2])),
    "overrides-not-json": lambda f, c: f[c].attrs.__setitem__("overrides", "{"),
    "cases-external": lambda f, c: _replace(f, "cases", _external("/nonexistent.h5", "/cases")),
}


@pytest.mark.parametrize("attack", list(STUDY_ATTACKS))
def test_tampered_study_files_are_refused(cli, study_file, tmp_path, attack):
    spec, good_out = study_file
    p = tmp_path / "s.h5"
    shutil.copy(good_out, p)
    with h5py.File(p, "r+") as f:
        STUDY_ATTACKS[attack](f, "cases/" + sorted(f["cases"])[0] if "cases" in f else None)
    assert_error(cli("info", p), 2, "not a valid hbcont file")
    assert_error(cli("study", spec, "--resume", "-o", p), 2, "not a valid hbcont file")


@pytest.fixture(scope="module")
def orbit_file(tmp_path_factory):
    from hbcont.io.orbit_file import save_orbits
    root = tmp_path_factory.mktemp("orbit")
    p = root / "orbit.h5"
    save_orbits(hbcont.orbits(DUFFING, 0.8, stability=False), p)
    return p


ORBIT_ATTACKS = {
    "external-T": lambda f, o: _replace(f, f"{o}/T", _external("/etc/passwd", "/x")),
    "soft-loop-delta": lambda f, o: _replace(f, f"{o}/delta", _soft(f"/{o}/delta")),
    "omega-an-array": lambda f, o: f[o].attrs.__setitem__("omega", np.arange(3.0)),
    "compound-P_in": lambda f, o: _replace(f, f"{o}/P_in", _data(np.zeros(3, dtype=[("a", "f8")]))),
    "bomb-delta": lambda f, o: _replace(f, f"{o}/delta", _empty((10 ** 9,), chunks=(10 ** 5,))),
    "deep-json": lambda f, o: f[o].attrs.__setitem__("json_attrs", "[" * 100_000 + "]" * 100_000),
}


@pytest.mark.parametrize("attack", list(ORBIT_ATTACKS))
def test_tampered_orbits_are_refused(cli, orbit_file, tmp_path, attack):
    p = tmp_path / "o.h5"
    shutil.copy(orbit_file, p)
    with h5py.File(p, "r+") as f:
        ORBIT_ATTACKS[attack](f, "orbits/" + sorted(f["orbits"])[0])
    assert_error(cli("info", p), 2, "not a valid hbcont file")
    with pytest.raises(hbcont.InputError, match="not a valid hbcont file"):
        from hbcont.io.orbit_file import load_orbits
        load_orbits(p)
