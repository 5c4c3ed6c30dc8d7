"""``hbcont orbit`` through the command line, the ``/orbits`` HDF5 layout, ``hbcont info`` and ``plot``.

A Duffing branch is traced once; the commands that write files (and two bad inputs) run as
subprocesses, together (a thread pool), the other bad inputs through :func:`hbcont.cli.main` in
this process (the same code without a new interpreter per case).  Bad input exits with 2 and one
line on stderr naming what is wrong (design.md section 4.2); the files are read back with h5py
alone (docs/hdf5.md) and with :func:`hbcont.io.orbit_file.load_orbits`.
"""
from __future__ import annotations

import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import numpy as np
import pytest

import hbcont
from hbcont.io.orbit_file import load_orbits

REPO = Path(__file__).resolve().parents[2]
DUFFING = REPO / "studies" / "examples" / "duffing.toml"
PAPER = REPO / "studies" / "paper" / "paper.toml"
#: the datasets (n_t,) every ship orbit has (design.md section 4.3)
SHIP_DATASETS = ("T", "delta", "delta_dot", "z_dot", "force", "P_in", "P_e", "P_a", "e_k")

GOOD = {
    "branch-omega": ["orbit", "{b}", "--branch", "continuation", "--omega", "1.5", "-o", "{b}"],
    "ship-config": ["orbit", str(PAPER), "--omega", "0.3", "--harmonics", "3", "-o", "{d}/ship.h5", "--figure",
                    "{d}/ship.png", "--station", "equipment", "--station", "0.5", "--samples", "256"],
}
#: bad inputs run as subprocesses (the others in this process)
SUBPROCESS_BAD = ("omega-outside-the-branch",)
#: name -> (argv, text the one stderr line must contain)
BAD = {
    "omega-outside-the-branch": (["orbit", "{b}", "--omega", "9"], "omega"),
    "index-out-of-range": (["orbit", "{b}", "--index", "100000"], "index"),
    "unknown-station": (["orbit", str(PAPER), "--omega", "0.3", "--station", "bow"], "station"),
    "station-off-the-hull": (["orbit", str(PAPER), "--omega", "0.3", "--station", "1.5"], "station"),
    "station-of-a-model-without-hull": (["orbit", "{b}", "--omega", "1.5", "--station", "0.5"], "station"),
    "unknown-branch": (["orbit", "{b}", "--branch", "nope", "--omega", "1.5"], "nope"),
    "omega-and-index": (["orbit", "{b}", "--omega", "1.5", "--index", "3"], "--index"),
    "neither-omega-nor-index": (["orbit", "{b}"], "--omega"),
    "index-of-a-config": (["orbit", str(DUFFING), "--index", "3"], "--index"),
    "harmonics-of-a-stored-branch": (["orbit", "{b}", "--omega", "1.5", "--harmonics", "5"], "--harmonics"),
    "figure-suffix": (["orbit", "{b}", "--omega", "1.5", "--figure", "{d}/fig.txt"], "--figure"),
}


def _run(argv, d, b):
    cmd = [sys.executable, "-m", "hbcont.cli", *[a.format(d=d, b=b) for a in argv]]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=REPO)
    return r.returncode, r.stdout, r.stderr


def _main(argv, d, b):
    """:func:`hbcont.cli.main` in this process: (exit status, stdout, stderr)."""
    import contextlib
    import io

    from hbcont.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([a.format(d=d, b=b) for a in argv])
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("orbit")
    b = d / "branch.h5"
    hbcont.save(hbcont.trace(DUFFING, harmonics=3), b)
    jobs = {**GOOD, **{k: BAD[k][0] for k in SUBPROCESS_BAD}}
    with ThreadPoolExecutor(max_workers=3) as pool:
        futures = {k: pool.submit(_run, argv, d, b) for k, argv in jobs.items()}
        out = {k: f.result() for k, f in futures.items()}
    out.update({k: _main(v[0], d, b) for k, v in BAD.items() if k not in SUBPROCESS_BAD})
    out["branch-index"] = _main(["orbit", "{b}", "--index", "3", "-o", "{d}/index.h5", "--json"], d, b)
    out["info"] = _main(["info", "{b}"], d, b)
    out["info-json"] = _main(["info", "{b}", "--json"], d, b)
    out["plot-peaks"] = _main(["plot", "{b}", "-o", "{d}/peaks.png", "--quantity", "P_a_peak", "--db"], d, b)
    return d, b, out


@pytest.mark.parametrize("name", list(BAD))
def test_bad_input_exits_2_with_one_line(runs, name):
    _, _, out = runs
    rc, stdout, stderr = out[name]
    lines = stderr.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and lines[0].startswith("hbcont: error:"), (rc, stderr)
    assert BAD[name][1] in lines[0] and "Traceback" not in stderr


def test_orbits_of_a_stored_branch_are_appended_to_its_file(runs):
    d, b, out = runs
    rc, stdout, stderr = out["branch-omega"]
    assert rc == 0, stderr
    assert "3 orbit(s) at Omega = 1.5" in stdout
    assert list(hbcont.load_all(b)) == ["continuation"]                       # the branch is kept
    orbits = load_orbits(b)
    assert list(orbits) == [f"continuation-omega1.5-{k}" for k in (1, 2, 3)]
    assert [o.attrs["stable"] for o in orbits.values()] == [True, False, True]
    ref = hbcont.orbits(hbcont.load(b), 1.5)
    for o, r in zip(orbits.values(), ref):
        assert o.omega == r.omega and o.period == r.period and o.harmonics == r.harmonics
        for k, v in r.arrays.items():
            assert np.array_equal(o.arrays[k], v), k
        for k, v in r.spectra.items():
            assert np.array_equal(o.spectra[k], v), k
        assert o.peaks() == r.peaks() and o.attrs["element_labels"] == r.attrs["element_labels"]


def test_index_and_json(runs):
    d, b, out = runs
    rc, stdout, stderr = out["branch-index"]
    assert rc == 0, stderr
    data = json.loads(stdout)
    branch = hbcont.load(b)
    assert len(data) == 1 and data[0]["name"] == "continuation-index3" and data[0]["omega"] == branch.omega[3]
    assert data[0]["P_a_peak"] == pytest.approx(branch.P_a_peak[3], rel=1e-14)
    assert data[0]["force_peak"] == pytest.approx(branch.force_peak[3], rel=1e-14)


def test_ship_orbit_file_has_the_documented_layout(runs):
    d, _, out = runs
    rc, stdout, stderr = out["ship-config"]
    assert rc == 0, stderr
    assert " W" in stdout and " N" in stdout and " J" in stdout and " m" in stdout     # SI units
    with h5py.File(d / "ship.h5", "r") as f:
        assert int(f.attrs["schema_version"]) == 1 and "branches" in f
        names = list(f["orbits"])
        assert names and all(n.startswith("point-omega0.3") for n in names)
        g = f["orbits"][names[0]]
        assert g.attrs["omega"] == 0.3 and g.attrs["period"] == 1 and g.attrs["harmonics"] == 3
        n_t = g["T"].shape[0]
        assert n_t == 256
        for ds in SHIP_DATASETS:
            assert g[ds].shape == (n_t,), ds
        assert g["hull"].shape == (2, n_t) and np.allclose(g["stations"][()], [0.25, 0.5])
        assert g["p_in"].shape == (g["x"].shape[0], n_t) and g["p_in_mean"].shape == g["x"].shape
        assert set(g["spectra"]) >= {"delta", "P_e", "force"} and g["spectra/P_e"].shape == (7,)
        for a in ("Omega0", "power_scale", "wave_amplitude", "equipment_mass", "P_e_peak", "P_a_peak",
                  "e_k_peak", "force_peak"):
            assert a in g.attrs, a
        assert abs(np.mean(g["P_e"][()])) < 1e-12 * np.max(np.abs(g["P_e"][()]))
    assert (d / "ship.png").stat().st_size > 10000


def test_figure_labels_carry_si_units_or_say_nondimensional(runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hbcont.plotting import plot_orbit
    d, b, _ = runs
    orbits = list(load_orbits(d / "ship.h5").values())
    for nondim, mark in ((False, ("[W]", "[J]", "[m]", "[N]", "[s]", "[W/m]")), (True, ("nondimensional",))):
        fig, axes = plot_orbit(orbits, nondimensional=nondim)
        labels = " ".join(ax.get_xlabel() + " " + ax.get_ylabel() for ax in axes.flat)
        assert all(m in labels for m in mark), (nondim, labels)
        assert ("[W]" in labels) is not nondim and axes.shape == (3, 4)
        plt.close(fig)
    fig, axes = plot_orbit(list(load_orbits(b).values()))          # an MDOF model: its own units, 2 x 3 panels
    assert axes.shape == (2, 3) and "element force" in axes[0, 2].get_ylabel()
    assert len(axes[0, 1].get_lines()) == 3
    plt.close(fig)


def test_info_lists_the_orbits_and_plot_draws_the_peaks(runs):
    d, _, out = runs
    rc, stdout, stderr = out["info"]
    assert rc == 0, stderr
    assert sum(line.startswith("  orbit continuation-omega1.5-") for line in stdout.splitlines()) == 3
    rc, stdout, stderr = out["info-json"]
    assert rc == 0 and [o["name"] for o in json.loads(stdout)["orbits"]][0] == "continuation-omega1.5-1"
    rc, stdout, stderr = out["plot-peaks"]
    assert rc == 0, stderr
    assert (d / "peaks.png").stat().st_size > 5000
