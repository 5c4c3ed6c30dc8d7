"""Reproduce the input-power figures 2, 3, 4 and 6 of Xiong, Xing & Price (2004).

Run from the repository root:

    python3 studies/paper/reproduce.py

Writes docs/figures/paper_fig{2,3,4,6}.png, docs/figures/paper_sensitivity.png and
studies/paper/results.json (every number quoted in docs/paper-reproduction.md).

Everything is computed with hbcont's first-harmonic model (the paper's closed
form) through naive frequency sweeps (`hbcont.sweep`).  For a linear isolator
(p = q = 1) the response is unique, so the sweep is exact; for q = 1 and p != 1
no jump is expected and the script checks that every sweep reports none.

Peaks are located on the sweep grid and then refined by a bounded Brent search
of <P_in>(Omega), each evaluation being a one-point solve.

Only wiring lives here: library calls, peak refinement, a few differences of dB
curves, and matplotlib.
"""
from __future__ import annotations

import copy
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import minimize_scalar  # noqa: E402
from scipy.signal import find_peaks  # noqa: E402

import hbcont  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ROOT / "docs" / "figures"
RESULTS = Path(__file__).resolve().parent / "results.json"

# The paper's parameters (section 7).  added_mass (rho_a) and fluid_damping (b)
# are not given in the paper: they are hbcont's choices (studies/paper/paper.toml).
BASE = {
    "ship": dict(length=143.0, breadth=21.3, draught=7.5, mass=2.35e7, EI=5.43e12, added_mass=0.0,
                 fluid_damping=1.9e4, elastic_modes=3),
    "equipment": dict(mass=9.6e3, position=0.25),
    "isolator": dict(stiffness=1.92e6, damping=2.0e3, p=1.0, q=1.0),
    "wave": dict(amplitude=1.0, wavelength=143.0),
    "analysis": dict(omega_min=0.05, omega_max=3.0),
}
STEP = 0.001               # sweep step in Omega (half-power width of the sharpest peak is ~0.008)
DB_REF = 1e-12             # W, the paper's dB reference
ELASTIC_BAND = (0.3, 3.0)  # above the skirt of the rigid-body resonance at Omega = 0.081
PAPER = {
    "frequencies_hz": [0.18, 0.18, 1.01, 2.75, 5.37],
    "peak_omegas": [0.08, 0.08, 0.45, 1.22, 2.39],
}
PEAK_NAMES = ["rigid (heave+pitch)", "isolator", "elastic 1", "elastic 2", "elastic 3"]
DB_LABEL = r"$\langle P_{in} \rangle$ [dB re $10^{-12}$ W]"
OMEGA_LABEL = r"$\Omega = \omega_e / \Omega_0$"

plt.rcParams.update({"font.size": 10, "axes.labelsize": 11, "legend.fontsize": 9, "lines.linewidth": 1.3,
                     "savefig.dpi": 200, "figure.dpi": 100})

CHECKS = {"sweeps": 0, "points": 0, "jumps": 0, "max_abs_power_balance": 0.0, "failed_newton_attempts": 0}


# ------------------------------------------------------------------ wiring
def config(*, wavelength=None, wavelength_over_length=None, elastic_modes=None, p=None, fluid_damping=None,
           added_mass=None):
    """A copy of BASE with the given changes."""
    c = copy.deepcopy(BASE)
    if wavelength is not None:
        c["wave"] = dict(amplitude=1.0, wavelength=float(wavelength))
    if wavelength_over_length is not None:
        c["wave"] = dict(amplitude=1.0, wavelength_over_length=float(wavelength_over_length))
    if elastic_modes is not None:
        c["ship"]["elastic_modes"] = int(elastic_modes)
    if p is not None:
        c["isolator"]["p"] = float(p)
    if fluid_damping is not None:
        c["ship"]["fluid_damping"] = float(fluid_damping)
    if added_mass is not None:
        c["ship"]["added_mass"] = float(added_mass)
    return c


def to_db(P, scale):
    return 10.0 * np.log10(np.asarray(P) * scale / DB_REF)


def run_sweep(cfg, step=STEP, **window):
    """An up-sweep; records the checks (no jump, power balance closed)."""
    b = hbcont.sweep(cfg, direction="up", step=step, method="paper", stability=False, **window)
    CHECKS["sweeps"] += 1
    CHECKS["points"] += len(b)
    CHECKS["jumps"] += len(b.jumps)
    CHECKS["failed_newton_attempts"] += int(b.attrs.get("failed_attempts", 0))
    CHECKS["max_abs_power_balance"] = max(CHECKS["max_abs_power_balance"], float(np.max(np.abs(b.balance))))
    return b


def db_at(cfg, omega):
    """<P_in> in dB at one frequency (a one-point solve)."""
    b = hbcont.solve(cfg, float(omega), method="paper", stability=False)
    return float(to_db(b.P_in[0], b.attrs["power_scale"]))


def spectrum(cfg, name):
    """Sweep, locate and refine the peaks of <P_in>; label them by mode."""
    b = run_sweep(cfg)
    scale = b.attrs["power_scale"]
    w, P = np.asarray(b.omega), np.asarray(b.P_in)
    dB = to_db(P, scale)
    idx, _ = find_peaks(dB, prominence=0.5)
    model = hbcont.build_model(cfg)
    targets = {"rigid (heave+pitch)": model.Xi[0], "isolator": 1.0}
    targets.update({f"elastic {n}": x for n, x in enumerate(model.Xi[2:], 1)})
    peaks = {}
    for i in idx:
        r = minimize_scalar(lambda x: -db_at(cfg, x), bounds=(w[i - 1], w[i + 1]), method="bounded",
                            options={"xatol": 1e-7})
        om, val = float(r.x), -float(r.fun)
        label = min(targets, key=lambda k: abs(targets[k] - om))
        if abs(targets[label] - om) > 0.03 or label in peaks:
            label = f"other {om:.4f}"
        peaks[label] = {"omega": om, "dB": val}
    # plotted curve: grid points plus the refined peaks
    wp = np.concatenate([w, [v["omega"] for v in peaks.values()]])
    dp = np.concatenate([dB, [v["dB"] for v in peaks.values()]])
    order = np.argsort(wp)
    return {"name": name, "cfg": cfg, "branch": b, "omega": w, "P": P, "dB": dB, "scale": scale, "peaks": peaks,
            "plot_omega": wp[order], "plot_dB": dp[order], "jumps": len(b.jumps),
            "termination": b.termination.value}


def band_mask(w, band):
    return (w >= band[0] - 1e-12) & (w <= band[1] + 1e-12)


def compare(A, B):
    """Several measures of 'A is X dB above B' (same uniform Omega grid)."""
    assert np.allclose(A["omega"], B["omega"])
    w, d = A["omega"], A["dB"] - B["dB"]
    full = band_mask(w, (BASE["analysis"]["omega_min"], BASE["analysis"]["omega_max"]))
    el = band_mask(w, ELASTIC_BAND)
    out = {
        # A's refined peak frequency, B evaluated there
        "at_peaks_of_A": {k: v["dB"] - db_at(B["cfg"], v["omega"]) for k, v in A["peaks"].items()},
        # peak of A minus peak of B for the same mode (where both have one)
        "peak_to_peak": {k: A["peaks"][k]["dB"] - B["peaks"][k]["dB"] for k in A["peaks"] if k in B["peaks"]},
        "max_level_difference": float(np.max(A["plot_dB"]) - np.max(B["plot_dB"])),
        "max_difference": float(np.max(d)), "omega_of_max_difference": float(w[np.argmax(d)]),
        "min_difference": float(np.min(d)), "omega_of_min_difference": float(w[np.argmin(d)]),
        "mean_dB_difference_full_band": float(np.mean(d[full])),
        "median_dB_difference_full_band": float(np.median(d[full])),
        "mean_dB_difference_elastic_band": float(np.mean(d[el])),
        "band_power_ratio_dB_full_band": float(10 * np.log10(np.mean(A["P"][full]) / np.mean(B["P"][full]))),
        "band_power_ratio_dB_elastic_band": float(10 * np.log10(np.mean(A["P"][el]) / np.mean(B["P"][el]))),
    }
    return out


def summary(s):
    return {"peaks": s["peaks"], "jumps": s["jumps"], "termination": s["termination"],
            "max_dB": float(np.max(s["plot_dB"])), "mean_dB": float(np.mean(s["dB"])),
            "band_power_dB": float(to_db(np.mean(s["P"]), s["scale"]))}


def finish(fig, name):
    fig.tight_layout()
    path = FIGURES / name
    fig.savefig(path)
    plt.close(fig)
    return str(path.relative_to(ROOT))


def mark_peaks(ax, s, names=None, dy=1.5):
    for k, v in s["peaks"].items():
        if names is None or k in names:
            ax.annotate(f"{v['omega']:.3f}", (v["omega"], v["dB"]), xytext=(2 if v["omega"] < 0.2 else 0, 4),
                        textcoords="offset points", ha="left" if v["omega"] < 0.2 else "center", fontsize=7.5)


# ------------------------------------------------------------------ figures
def natural_frequencies():
    m = hbcont.build_model(BASE)
    wet, dry, xi = m.natural_frequencies_hz, m.dry_frequencies_hz, m.Xi
    rho_b = BASE["ship"]["mass"] / BASE["ship"]["length"]
    k_w = 1025.0 * 9.81 * BASE["ship"]["breadth"]
    rows = []
    for n, name in enumerate(["heave", "pitch", "elastic 1", "elastic 2", "elastic 3"]):
        rows.append({"mode": name, "paper_hz": PAPER["frequencies_hz"][n], "wet_hz": float(wet[n]),
                     "dry_hz": float(dry[n]), "Xi": float(xi[n]), "paper_peak_omega": PAPER["peak_omegas"][n],
                     "paper_hz_as_omega": PAPER["frequencies_hz"][n] * 2 * np.pi / m.Omega0})
    # added mass: every wet frequency scales as 1/sqrt(1 + rho_a/rho_b)
    ratios = [0.0, 0.005, 0.01, 0.0142, 0.02, 0.05, 0.1]
    strip = 1025.0 * np.pi * BASE["ship"]["breadth"] ** 2 / 8.0  # 2-D heave added mass of a half-circle of beam B
    ratios.append(strip / rho_b)
    table = []
    for r in ratios:
        mr = hbcont.build_model(config(added_mass=r * rho_b))
        table.append({"rho_a_over_rho_b": r, "rho_a": r * rho_b, "wet_hz": [float(f) for f in mr.natural_frequencies_hz]})
    # interval of rho_a/rho_b for which every wet frequency rounds to the paper's printed value
    lo, hi = 0.0, np.inf
    for f0, fp in zip(wet, PAPER["frequencies_hz"]):
        half = 0.005
        lo = max(lo, (f0 / (fp + half)) ** 2 - 1.0)
        hi = min(hi, (f0 / (fp - half)) ** 2 - 1.0)
    return {"Omega0_rad_s": m.Omega0, "rho_b": rho_b, "k_w": k_w,
            "rigid_formula_hz": float(np.sqrt(k_w / rho_b) / (2 * np.pi)), "modes": rows,
            "added_mass_table": table, "strip_theory_added_mass": strip,
            "rho_a_over_rho_b_interval_matching_all_printed": [float(lo), float(hi)] if lo < hi else None}


def wave_integrals():
    """|int W_n exp(-ikx) dx| / sqrt(int W_n^2 dx) [m^0.5] per mode: how well each wave matches each mode."""
    cases = {"2L": 286.0, "L": 143.0, "L/2": 71.5, "50 m (0.35L)": 50.0, "L/4": 35.75, "15 m": 15.0}
    out = {}
    for name, lam in cases.items():
        modes = hbcont.build_model(config(wavelength=lam)).modes
        S = modes.wave_integrals(2 * np.pi / lam)
        out[name] = [float(v) for v in np.abs(S) / np.sqrt(modes.modal_mass_integral)]
    return {"modes": ["heave", "pitch", "elastic 1", "elastic 2", "elastic 3"], "normalised_abs": out}


def fig_flex_vs_rigid(wavelength, fig_no, legend_x=0.62):
    flex = spectrum(config(wavelength=wavelength), f"elastic, lambda={wavelength} m")
    rigid = spectrum(config(wavelength=wavelength, elastic_modes=0), f"rigid, lambda={wavelength} m")
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(rigid["plot_omega"], rigid["plot_dB"], ":", color="k", lw=1.6, label="rigid base model")
    ax.plot(flex["plot_omega"], flex["plot_dB"], "-", color="C0", label="elastic beam-like ship model")
    mark_peaks(ax, flex)
    ax.set_xlabel(OMEGA_LABEL)
    ax.set_ylabel(DB_LABEL)
    ax.set_xlim(BASE["analysis"]["omega_min"], BASE["analysis"]["omega_max"])
    ax.set_title(f"Fig. {fig_no}: power input by a wave of wavelength {wavelength:g} m (p = q = 1)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(legend_x, 1.0))
    path = finish(fig, f"paper_fig{fig_no}.png")
    return {"figure": path, "wavelength_m": wavelength, "elastic": summary(flex), "rigid": summary(rigid),
            "elastic_minus_rigid": compare(flex, rigid)}, flex, rigid


def intervals(w, mask):
    """[first, last] Omega of each run of True in mask."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return [[float(w[a]), float(w[b - 1])] for a, b in zip(edges[::2], edges[1::2])]


def fig4():
    cases = [(2.0, "2L", "-", "C0"), (1.0, "L", ":", "C1"), (0.5, "L/2", "--", "C2"), (0.35, "0.35L", None, "C4"),
             (0.25, "L/4", (0, (7, 3)), "C3")]
    specs = {lab: spectrum(config(wavelength_over_length=r), f"lambda={lab}") for r, lab, _, _ in cases}
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for r, lab, ls, col in cases:
        if ls is None:       # 0.35L is in the text, not in the paper's Fig. 4
            continue
        s = specs[lab]
        ax.plot(s["plot_omega"], s["plot_dB"], linestyle=ls, color=col, lw=1.6 if ls == ":" else 1.3,
                label=rf"$\lambda$ = {lab}")
    ax.set_xlabel(OMEGA_LABEL)
    ax.set_ylabel(DB_LABEL)
    ax.set_xlim(BASE["analysis"]["omega_min"], BASE["analysis"]["omega_max"])
    ax.set_title("Fig. 4: influence of wavelength, linear system (p = 1, q = 1)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.62, 1.0))
    path = finish(fig, "paper_fig4.png")

    labels = [lab for _, lab, _, _ in cases]
    w = specs["L"]["omega"]
    stack = np.array([specs[lab]["dB"] for lab in labels])
    top = np.array(labels)[np.argmax(stack, axis=0)]
    plotted = ["2L", "L", "L/2", "L/4"]
    top4 = np.array(plotted)[np.argmax(np.array([specs[lab]["dB"] for lab in plotted]), axis=0)]
    largest_at_peak = {}
    for k in specs["L"]["peaks"]:
        vals = {lab: specs[lab]["peaks"][k]["dB"] for lab in labels if k in specs[lab]["peaks"]}
        largest_at_peak[k] = max(vals, key=vals.get)
    low = w < ELASTIC_BAND[0]
    out = {
        "figure": path,
        "spectra": {lab: summary(specs[lab]) for lab in labels},
        "largest_wavelength_at_each_peak": largest_at_peak,
        "fraction_of_band_where_largest_of_plotted_four": {lab: float(np.mean(top4 == lab)) for lab in plotted},
        "fraction_of_band_where_largest_of_all_five": {lab: float(np.mean(top == lab)) for lab in labels},
        "fraction_below_omega_0.3_where_2L_largest_of_four": float(np.mean(top4[low] == "2L")),
        "intervals_where_2L_largest_of_four": intervals(w, top4 == "2L"),
        "L_quarter_minus_L": compare(specs["L/4"], specs["L"]),
        "twoL_minus_L": compare(specs["2L"], specs["L"]),
    }
    return out, specs


def fig6(spec_p1):
    ps = [0.5, 1.0, 1.5, 2.0, 3.0]
    styles = {0.5: (":", "C1"), 1.0: ("-", "k"), 2.0: ("--", "C0"), 3.0: ("-.", "C3")}
    specs = {p: (spec_p1 if p == 1.0 else spectrum(config(wavelength_over_length=1.0, p=p), f"p={p}")) for p in ps}
    windows = {"isolator": (0.96, 1.06, 1e-4), "elastic 2": (1.220, 1.238, 2e-5)}
    zoom = {}
    for key, (a, b_, st) in windows.items():
        zoom[key] = {p: run_sweep(config(wavelength_over_length=1.0, p=p), step=st, omega_min=a, omega_max=b_)
                     for p in styles}
    fig = plt.figure(figsize=(7.5, 7.0))
    gs = fig.add_gridspec(2, 2, height_ratios=[1.25, 1.0])
    ax = fig.add_subplot(gs[0, :])
    for p, (ls, col) in styles.items():
        s = specs[p]
        ax.plot(s["plot_omega"], s["plot_dB"], linestyle=ls, color=col, lw=1.6 if ls == ":" else 1.2, label=f"p = {p:g}")
    ax.set_xlabel(OMEGA_LABEL)
    ax.set_ylabel(DB_LABEL)
    ax.set_xlim(BASE["analysis"]["omega_min"], BASE["analysis"]["omega_max"])
    ax.set_title(r"Fig. 6: effect of nonlinear damping ($q = 1$, $\lambda = L$). (a) overall effect", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.62, 1.0), ncol=2)
    for j, (key, title) in enumerate([("isolator", r"(b) local effect near $\Omega = 1$ (isolator)"),
                                      ("elastic 2", r"(c) local effect near $\Omega = 1.229$ (elastic 2)")]):
        axz = fig.add_subplot(gs[1, j])
        for p, (ls, col) in styles.items():
            b = zoom[key][p]
            axz.plot(b.omega, to_db(b.P_in, b.attrs["power_scale"]), linestyle=ls, color=col,
                     lw=1.6 if ls == ":" else 1.2, label=f"p = {p:g}")
        axz.set_xlabel(OMEGA_LABEL)
        axz.set_ylabel(DB_LABEL)
        axz.set_title(title, fontsize=9.5)
        axz.grid(True, alpha=0.3)
        axz.legend(fontsize=7.5)
    path = finish(fig, "paper_fig6.png")

    lin = specs[1.0]
    out = {"figure": path, "p_values": ps, "spectra": {}, "minus_linear": {}}
    for p in ps:
        s = specs[p]
        out["spectra"][f"{p:g}"] = summary(s)
        if p == 1.0:
            continue
        d = s["dB"] - lin["dB"]
        peaks_diff = {k: s["peaks"][k]["dB"] - lin["peaks"][k]["dB"] for k in s["peaks"] if k in lin["peaks"]}
        shift = {k: s["peaks"][k]["omega"] - lin["peaks"][k]["omega"] for k in s["peaks"] if k in lin["peaks"]}
        out["minus_linear"][f"{p:g}"] = {
            "peak_value_difference_dB": peaks_diff, "peak_omega_shift": shift,
            "max_abs_difference_dB": float(np.max(np.abs(d))), "omega_of_max_abs_difference": float(
                lin["omega"][np.argmax(np.abs(d))]),
            "mean_difference_dB": float(np.mean(d)),
            "fraction_of_band_with_abs_difference_below_0.1dB": float(np.mean(np.abs(d) < 0.1)),
            "zoom_jumps": {k: len(zoom[k][p].jumps) for k in zoom if p in zoom[k]},
        }
    # highest interior local maximum inside each zoom window (a peak flattened by damping has too little
    # prominence to be found on the full grid); None when the curve has no local maximum there
    out["zoom_local_maxima"] = {}
    for key in zoom:
        res = {}
        for p, b in zoom[key].items():
            d = to_db(b.P_in, b.attrs["power_scale"])
            idx, _ = find_peaks(d)
            if len(idx):
                i = int(idx[np.argmax(d[idx])])
                res[f"{p:g}"] = {"omega": float(b.omega[i]), "dB": float(d[i])}
            else:
                res[f"{p:g}"] = None
        for v in res.values():
            if v is not None:
                v["minus_linear_dB"] = v["dB"] - res["1"]["dB"]
        out["zoom_local_maxima"][key] = res
    out["eta"] = {f"{p:g}": float(hbcont.build_model(config(p=p)).eta) for p in ps}
    out["zoom_windows"] = {k: list(v) for k, v in windows.items()}
    return out


def sensitivity(spec_L, fig2_pair, fig3_pair):
    """Fluid damping b x0.5, x1, x2 (peak heights, Fig. 2/3 measures) and rho_a (frequencies)."""
    b0 = BASE["ship"]["fluid_damping"]
    factors = [0.5, 1.0, 2.0]
    atL = {f: (spec_L if f == 1.0 else spectrum(config(wavelength_over_length=1.0, fluid_damping=f * b0), f"b x{f}"))
           for f in factors}
    out = {"fluid_damping_factors": factors, "b_nominal": b0, "lambda_L_peaks": {}, "flex_minus_rigid": {}}
    for f in factors:
        out["lambda_L_peaks"][f"{f:g}"] = {k: v["dB"] for k, v in atL[f]["peaks"].items()}
        out["lambda_L_peaks"][f"{f:g}_omega"] = {k: v["omega"] for k, v in atL[f]["peaks"].items()}
    for lam, pair in ((50.0, fig2_pair), (15.0, fig3_pair)):
        res = {}
        for f in factors:
            if f == 1.0:
                flex, rigid = pair
            else:
                flex = spectrum(config(wavelength=lam, fluid_damping=f * b0), "flex")
                rigid = spectrum(config(wavelength=lam, fluid_damping=f * b0, elastic_modes=0), "rigid")
            c = compare(flex, rigid)
            res[f"{f:g}"] = {"at_elastic_peaks": {k: v for k, v in c["at_peaks_of_A"].items() if k.startswith("elastic")},
                             "max_level_difference": c["max_level_difference"],
                             "mean_dB_difference_full_band": c["mean_dB_difference_full_band"],
                             "band_power_ratio_dB_elastic_band": c["band_power_ratio_dB_elastic_band"]}
        out["flex_minus_rigid"][f"{lam:g} m"] = res

    nat = natural_frequencies()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.0), gridspec_kw={"width_ratios": [1.5, 1.0]})
    for f, ls, col in ((0.5, "--", "C0"), (1.0, "-", "k"), (2.0, ":", "C3")):
        s = atL[f]
        ax1.plot(s["plot_omega"], s["plot_dB"], linestyle=ls, color=col, lw=1.5 if ls == ":" else 1.2,
                 label=f"b = {f:g} x {b0:.2g} N s/m$^2$")
    ax1.set_xlabel(OMEGA_LABEL)
    ax1.set_ylabel(DB_LABEL)
    ax1.set_xlim(BASE["analysis"]["omega_min"], BASE["analysis"]["omega_max"])
    ax1.set_title(r"(a) fluid damping b ($\lambda = L$, p = q = 1, elastic ship)", fontsize=9.5)
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=8, loc="upper right")
    r = np.linspace(0.0, 0.03, 301)
    names = ["rigid 0.18 Hz", "elastic 1.01 Hz", "elastic 2.75 Hz", "elastic 5.37 Hz"]
    for j, n in enumerate([0, 2, 3, 4]):
        f0, fp = nat["modes"][n]["wet_hz"], PAPER["frequencies_hz"][n]
        ax2.plot(100 * r, 100 * (f0 / np.sqrt(1 + r) / fp - 1.0), color=f"C{j}", label=names[j])
    iv = nat["rho_a_over_rho_b_interval_matching_all_printed"]
    if iv:
        ax2.axvspan(100 * iv[0], 100 * iv[1], color="grey", alpha=0.3,
                    label="all four round to the\npaper's printed values")
    ax2.axhline(0.0, color="k", lw=0.8)
    ax2.set_xlabel(r"added mass $\rho_a / \rho_b$ [%]")
    ax2.set_ylabel("our wet frequency / paper's - 1 [%]")
    ax2.set_title(r"(b) added mass $\rho_a$ vs the paper's frequencies", fontsize=9.5)
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7.5)
    out["figure"] = finish(fig, "paper_sensitivity.png")
    return out, nat


def rounded(x, nd=4):
    if isinstance(x, dict):
        return {k: rounded(v, nd) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [rounded(v, nd) for v in x]
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return float(f"{x:.{nd + 2}g}") if abs(x) < 1e-2 and x != 0 else round(x, nd)
    if isinstance(x, np.integer):
        return int(x)
    return x


def main():
    t0 = time.time()
    FIGURES.mkdir(parents=True, exist_ok=True)
    results = {"parameters": BASE, "sweep_step": STEP, "elastic_band": ELASTIC_BAND, "paper": PAPER}
    results["fig2"], f2, r2 = fig_flex_vs_rigid(50.0, 2)
    results["fig3"], f3, r3 = fig_flex_vs_rigid(15.0, 3, legend_x=0.54)
    results["fig4"], specs4 = fig4()
    results["fig6"] = fig6(specs4["L"])
    results["sensitivity"], results["natural_frequencies"] = sensitivity(specs4["L"], (f2, r2), (f3, r3))
    results["wave_integrals"] = wave_integrals()
    results["checks"] = dict(CHECKS)
    results["runtime_s"] = time.time() - t0
    RESULTS.write_text(json.dumps(rounded(results), indent=1) + "\n", encoding="utf-8")
    print(f"wrote {RESULTS.relative_to(ROOT)} and docs/figures/paper_*.png in {results['runtime_s']:.0f} s "
          f"({CHECKS['sweeps']} sweeps, {CHECKS['points']} points, {CHECKS['jumps']} jumps, "
          f"max |power balance| {CHECKS['max_abs_power_balance']:.1e})")


if __name__ == "__main__":
    main()
