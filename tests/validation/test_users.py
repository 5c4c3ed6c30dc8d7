"""What a user sees (issue 17): progress reports and bars, logging, one-line messages, CSV export, figures.

* the core reports progress only through callbacks (never prints); the CLI draws bars only on a
  terminal and never with --quiet or a pipe;
* ``import hbcont`` configures no logging; -v shows folds and bifurcations, -vv every step;
* ``hbcont export --csv`` writes what the HDF5 file holds;
* figures take labels and units from the model and explain every mark in the legend.
"""
from __future__ import annotations

import csv
import io
import logging
import os
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import hbcont  # noqa: E402
from hbcont.cli import main  # noqa: E402
from hbcont.cli.progress import ProgressBars  # noqa: E402
from hbcont.cli.text import short_message  # noqa: E402
from hbcont.plotting import plot_branches, plot_comparison, plot_fold_curves, plot_overview, plot_study  # noqa: E402
from hbcont.plotting.labels import values  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DUFFING = REPO / "studies" / "examples" / "duffing.toml"
TWO_DOF = REPO / "studies" / "examples" / "two_dof.toml"
PAPER = REPO / "studies" / "paper" / "paper.toml"
#: a well-damped Duffing oscillator on a short window: quick ramps and steady states
FAST = {"model": "duffing", "duffing": {"damping": 0.2, "cubic": 1.0, "force": 0.3},
        "analysis": {"harmonics": 1, "omega_min": 1.2, "omega_max": 2.2}}


@pytest.fixture(scope="module")
def duffing_branch():
    return hbcont.trace(DUFFING, harmonics=1)


@pytest.fixture(scope="module")
def ship_branch():
    """A short window of the paper's rigid ship around its first jump (a few seconds)."""
    cfg = hbcont.load_config(PAPER).set_value("ship.elastic_modes", 0)
    return hbcont.trace(cfg, omega_min=0.3, omega_max=0.8)


# ------------------------------------------------------------------ progress


def test_every_driver_reports_progress_and_prints_nothing(capsys):
    tasks = {}
    for run in (lambda cb: hbcont.trace(DUFFING, harmonics=1, progress=cb),
                lambda cb: hbcont.sweep(DUFFING, "up", 0.05, harmonics=1, progress=cb),
                lambda cb: hbcont.ramp(FAST, "up", rate=0.02, progress=cb),
                lambda cb: hbcont.timesim(FAST, 1.5, start="hb", progress=cb)):
        events = []
        run(events.append)
        assert events, "no progress reported"
        for e in events:
            tasks.setdefault(e.task, []).append(e)
    assert set(tasks) == {"continuation", "stability", "sweep", "ramp", "steady-state"}
    cont = tasks["continuation"]
    assert cont[-1].omega == pytest.approx(3.0) and cont[-1].found == 2 and cont[-1].window == (0.5, 3.0)
    assert [e.done for e in tasks["stability"]][-1] == tasks["stability"][-1].total
    assert tasks["sweep"][-1].done == tasks["sweep"][-1].total and tasks["sweep"][-1].found == 1
    ramp = tasks["ramp"]
    assert ramp[-1].done == ramp[-1].total and all(a.done < b.done for a, b in zip(ramp, ramp[1:]))
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""


def test_progress_does_not_change_the_numbers():
    a = hbcont.ramp(FAST, "up", rate=0.02)
    b = hbcont.ramp(FAST, "up", rate=0.02, progress=lambda p: None)
    np.testing.assert_array_equal(a.amplitude, b.amplitude)
    np.testing.assert_array_equal(hbcont.trace(DUFFING, harmonics=1, progress=lambda p: None).omega,
                                  hbcont.trace(DUFFING, harmonics=1).omega)


def test_study_reports_cases_done():
    spec = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
            "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0},
            "study": {"stability": False, "grid": {"duffing.damping": [0.04, 0.4, 0.1]}}}
    events = []
    hbcont.study(spec, workers=1, progress=events.append)
    assert [(e.task, e.done, e.total) for e in events] == [("study", 1, 3), ("study", 2, 3), ("study", 3, 3)]


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("quiet", [False, True])
def test_cli_bars_on_a_terminal_only_without_quiet(tmp_path, monkeypatch, quiet):
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    argv = ["trace", str(DUFFING), "-o", str(tmp_path / "d.h5"), "--harmonics", "1"] + (["--quiet"] if quiet else [])
    assert main(argv) == 0
    text = term.getvalue()
    if quiet:
        assert text == ""
    else:
        assert "trace: |" in text and "2 folds" in text and "stability: 88/88 points" in text


def test_cli_draws_nothing_into_a_pipe(tmp_path):
    r = subprocess.run([sys.executable, "-m", "hbcont.cli", "sweep", str(DUFFING), "-o", str(tmp_path / "s.h5"),
                        "--direction", "up", "--step", "0.05"], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(REPO / "src")), timeout=300)
    assert r.returncode == 0 and r.stderr == "", r.stderr


def test_bars_count_points_across_pieces():
    bars, out = ProgressBars(True, _Terminal()), []
    from hbcont.progress import Progress
    for p in (Progress("continuation", 5, omega=0.5, window=(0.0, 1.0), found=1),
              Progress("continuation", 9, omega=0.9, window=(0.0, 1.0), found=2),
              Progress("continuation", 3, omega=0.2, window=(0.0, 1.0))):
        bars(p)
        out.append(bars._postfix(p))
    bars.close()
    assert out[-1].startswith("Omega = 0.2, 12 points, 2 folds")


# ------------------------------------------------------------------ logging and messages


def test_import_configures_no_logging():
    code = ("import logging, hbcont; lg = logging.getLogger('hbcont'); "
            "print(len(lg.handlers), lg.level, lg.propagate, len(logging.getLogger().handlers))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(REPO / "src")), timeout=120)
    assert r.stdout.split() == ["0", "0", "True", "0"], r.stdout + r.stderr


@pytest.mark.parametrize("flags, present, absent", [
    ([], [], ["INFO", "DEBUG"]),
    (["-v"], ["fold located at Omega", "continuation from Omega", "reached-end after 88 points"], ["DEBUG"]),
    (["-vv"], ["DEBUG hbcont.continuation.stepper: step to", "fold located"], [])])
def test_cli_verbosity(tmp_path, capsys, flags, present, absent):
    cfg = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
           "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0}}
    path = tmp_path / "d.toml"
    path.write_text(hbcont.load_config(cfg).text)
    assert main(["trace", str(path), "-o", str(tmp_path / "d.h5"), *flags]) == 0
    err = capsys.readouterr().err
    for text in present:
        assert text in err, err[-1500:]
    for text in absent:
        assert text not in err
    assert logging.getLogger("hbcont").handlers == []      # main() leaves logging as it found it


def test_long_messages_become_one_line_with_the_details_in_the_log(caplog):
    long = "step size 1e-08 fell below ds_min at Omega = 0.3; " + "; ".join(f"clause {i} " * 8 for i in range(9))
    with caplog.at_level(logging.INFO, logger="hbcont"):
        short = short_message(long)
    assert short.startswith("step size 1e-08 fell below ds_min at Omega = 0.3; clause 0")
    assert len(short) < 300 and "\n" not in short and "-v" in short
    assert " ".join(long.split()) in caplog.text
    assert short_message("short; enough") == "short; enough"


# ------------------------------------------------------------------ export


def test_export_csv_holds_the_branch(tmp_path, duffing_branch):
    h5 = hbcont.save(duffing_branch, tmp_path / "d.h5")
    assert main(["export", str(h5), "--csv", str(tmp_path / "csv")]) == 0
    with open(tmp_path / "csv" / "continuation.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header[:7] == ["omega", "amplitude", "peak", "P_in", "P_a", "P_fluid", "balance"]
    assert header[7:header.index("stable")] == ["P_a_peak", "force_peak"]    # the per-point peaks (MDOF: two)
    for key in ("P_a_peak", "force_peak"):
        np.testing.assert_array_equal(data[:, header.index(key)], getattr(duffing_branch, key))
    assert len(data) == len(duffing_branch)
    np.testing.assert_array_equal(data[:, 0], duffing_branch.omega)           # 17 digits: exact round trip
    np.testing.assert_array_equal(data[:, 1], duffing_branch.amplitude)
    np.testing.assert_array_equal(data[:, header.index("stable")], duffing_branch.stable.astype(float))
    k = header.index("x0")
    np.testing.assert_array_equal(data[:, k:], duffing_branch.coefficients)
    folds = np.genfromtxt(tmp_path / "csv" / "continuation.folds.csv", delimiter=",", names=True, dtype=None,
                          encoding="utf-8")
    np.testing.assert_array_equal(folds["omega"], duffing_branch.folds.omega)


def test_export_of_a_study_file_one_csv_per_case(tmp_path):
    spec = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
            "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0},
            "study": {"stability": False, "grid": {"duffing.force": [0.1, 0.3]}}}
    h5 = hbcont.save_study(hbcont.study(spec, workers=1), tmp_path / "s.h5")
    assert main(["export", str(h5), "--csv", str(tmp_path / "csv")]) == 0
    tables = (".folds.csv", ".bifurcations.csv", ".jumps.csv", ".cusps.csv")
    names = sorted(p.name for p in (tmp_path / "csv").glob("*.csv") if not p.name.endswith(tables))
    assert names == ["force=0.1_continuation.csv", "force=0.3_continuation.csv"]


# ------------------------------------------------------------------ figures


def _legend_texts(ax):
    texts = []
    for child in ax.get_children():
        if isinstance(child, matplotlib.legend.Legend):
            texts += [t.get_text() for t in child.get_texts()]
    return texts


def test_the_legend_explains_every_mark(duffing_branch):
    branches = hbcont.compare(DUFFING, step=0.05, harmonics=1)
    fig, ax = plot_comparison(branches)
    texts = " | ".join(_legend_texts(ax))
    for what in ("stable", "unstable", "fold", "sweep up", "sweep down", "jump"):
        assert what in texts, texts
    plt.close(fig)


def test_ship_labels_follow_the_paper(ship_branch):
    y, label = values(ship_branch, "P_in", db=True)
    assert "dB re $10^{-12}$ W" in label
    expected = 10 * np.log10(ship_branch.P_in * ship_branch.attrs["power_scale"] / 1e-12)
    np.testing.assert_allclose(y, expected, rtol=1e-12)
    fig, axes = plot_overview([ship_branch])
    titles = [a.get_title() for a in axes.flat]
    assert "Kinetic energy of the equipment" in titles and "E_k" not in titles
    assert "Omega_0" in axes.flat[0].get_xlabel()
    assert "per unit mass" in axes.flat[1].get_ylabel()
    for a in axes.flat:                                        # tick labels on the top panels too
        assert any(t.get_visible() and t.get_text() for t in a.get_xticklabels())
    plt.close(fig)


def test_mdof_labels_are_nondimensional_and_no_empty_or_noise_panel():
    b = hbcont.trace(TWO_DOF, harmonics=3)
    fig, axes = plot_overview([b])
    labels = " ".join(a.get_ylabel() + a.get_xlabel() for a in axes.flat)
    assert "10^{-12}" not in labels and "Omega_0" not in labels and "omega_e" not in labels
    titles = [a.get_title() for a in axes.flat]
    assert "Response amplitude, peak" in titles                   # instead of an empty E_k panel
    pa = axes.flat[3]
    assert not pa.get_lines()                                    # no curve of round-off noise
    assert any("zero to round-off" in t.get_text() for t in pa.texts)
    plt.close(fig)


def test_zoom_panels_one_per_jump_region():
    b = hbcont.trace(TWO_DOF, harmonics=3)                               # two narrow jump regions
    fig, mains = plot_branches([b], ["amplitude", "P_in"], zoom=True)
    assert len(mains) == 2
    zooms = [a for a in fig.axes if a not in mains]
    regions = b.jump_regions()
    assert len(regions) == 2 and len(zooms) == 2 * len(regions)
    for k, (lo, hi) in enumerate(regions):
        assert zooms[k].get_xlim()[0] < lo and zooms[k].get_xlim()[1] > hi
    plt.close(fig)


def test_no_zoom_on_a_region_wider_than_half_the_window(duffing_branch):
    """Duffing's jump region (1.33..2.65 of 0.5..3) widened fills the window: a zoom would show
    nothing the main panel does not, so none is drawn."""
    from hbcont.plotting.figures import ZOOM_MAX_WIDTH, zoom_regions

    (lo, hi), = duffing_branch.jump_regions()
    assert hi - lo > ZOOM_MAX_WIDTH * (duffing_branch.omega.max() - duffing_branch.omega.min())
    assert zoom_regions([duffing_branch]) == []
    fig, mains = plot_branches([duffing_branch], ["amplitude", "P_in"], zoom=True)
    assert len(fig.axes) == len(mains) == 2
    plt.close(fig)


def test_study_and_fold_curve_figures():
    spec = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
            "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0},
            "study": {"stability": False, "grid": {"duffing.force": [0.1, 0.2, 0.3]}}}
    fig, ax = plot_study(hbcont.study(spec, workers=1))
    assert {"force=0.1", "force=0.2", "force=0.3"} <= set(_legend_texts(ax))
    plt.close(fig)
    curves = hbcont.fold_curves(DUFFING, "duffing.damping", (0.2, 0.3), harmonics=1, seeds=0)
    fig, ax = plot_fold_curves(curves)
    cusp = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
    assert len(cusp) == 1 and cusp[0].get_ydata()[0] == pytest.approx(curves[0].cusps.param_value[0])
    assert ax.get_ylabel().startswith("duffing.damping")
    plt.close(fig)
