"""Isolator design maps: where the jump disappears, and the equipment's peak energy over (p, q).

Run from the repository root:  python3 studies/design/run.py
Writes results/design/*.h5, docs/figures/design_*.png and studies/design/summary.json.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hbcont  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FIG = ROOT / "docs" / "figures"
OUT = ROOT / "results" / "design"
C_PAPER = 2.0e3


def base(elastic_modes=3, p=2.0, q=2.0):
    cfg = hbcont.load_config(ROOT / "studies" / "paper" / "paper.toml")
    return cfg.set_value("ship.elastic_modes", elastic_modes).set_value("isolator.p", p).set_value("isolator.q", q)


def fold_map(cfg, param, window, label, seeds=7):
    t0 = time.perf_counter()
    curves = hbcont.fold_curves(cfg, param, window, harmonics=1, seeds=seeds)
    hbcont.save(curves, OUT / f"{label}.h5") if curves else None
    cusps = [dict(param_value=float(r["param_value"]), omega=float(r["omega"]), status=r["status"])
             for c in curves for r in c.cusps.rows()]
    top = max((float(c.arrays["param_value"].max()) for c in curves), default=None)
    return curves, {"param": param, "window": list(window), "curves": len(curves), "cusps": cusps,
                    "largest_param_with_a_fold": top, "seconds": round(time.perf_counter() - t0, 1)}


def plot_fold_map(ax, curves, param, scale=1.0, marks=(), log=True):
    for c in curves:
        ax.plot(c.omega, c.arrays["param_value"] / scale, "k-", lw=1.2)
        for r in c.cusps.rows():
            ax.plot(r["omega"], r["param_value"] / scale, "ko", mfc="white", ms=6)
    for value, text in marks:
        ax.axhline(value / scale, color="tab:red", ls=":", lw=1)
        ax.text(0.99, value / scale, text, color="tab:red", va="bottom", ha="right", fontsize=8,
                transform=ax.get_yaxis_transform())
    if log:
        ax.set_yscale("log")
    ax.set_xlabel(r"$\Omega = \omega_e/\Omega_0$")
    ax.grid(True, which="both", alpha=0.3)


def figure_damping(summary):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, modes, name in zip(axes, (0, 3), ("rigid ship", "flexible ship (3 elastic modes)")):
        curves, info = fold_map(base(modes), "isolator.damping", (200.0, 2e6), f"damping_{modes}")
        summary[f"damping_{'rigid' if modes == 0 else 'flexible'}"] = info
        plot_fold_map(ax, curves, "isolator.damping", C_PAPER, marks=((C_PAPER, "C (paper)"), (40 * C_PAPER, "40C"),
                                                                      (100 * C_PAPER, "100C")))
        top = info["largest_param_with_a_fold"]
        if top:
            ax.axhline(top / C_PAPER, color="tab:blue", ls="--", lw=1)
            ax.set_title(f"{name}: jump regions, p = q = 2; C* = {top:.4g} = {top / C_PAPER:.3g} C", fontsize=9)
        ax.set_xlim(0.2, 1.4)
    axes[0].set_ylabel("isolator damping C / C_paper")
    fig.tight_layout()
    fig.savefig(FIG / "design_damping.png", dpi=150)
    plt.close(fig)


def figure_q_and_a(summary):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    curves, info = fold_map(base(3, p=1.0, q=2.0), "isolator.q", (1.05, 3.0), "q_flexible")
    summary["q_flexible"] = info
    plot_fold_map(axes[0], curves, "isolator.q", log=False)
    axes[0].set_ylabel("stiffness exponent q")
    axes[0].set_title("folds in (Omega, q), p = 1, flexible ship", fontsize=9)
    curves, info = fold_map(base(3, p=1.0, q=2.0), "wave.amplitude", (0.05, 3.0), "amplitude_flexible")
    summary["amplitude_flexible"] = info
    plot_fold_map(axes[1], curves, "wave.amplitude")
    axes[1].set_ylabel("wave amplitude a [m]")
    axes[1].set_title("folds in (Omega, a), p = 1, q = 2, flexible ship\n"
                      "(Omega0 = sqrt(K a^(q-1)/M) varies with a)", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIG / "design_q_amplitude.png", dpi=150)
    plt.close(fig)


def figure_energy_map(summary):
    ps = np.array([0.5, 1.0, 1.5, 2.0, 3.0])
    qs = np.array([0.5, 1.0, 1.5, 2.0, 3.0])
    peak = np.full((ps.size, qs.size), np.nan)
    low = np.full_like(peak, np.nan)
    high = np.full_like(peak, np.nan)
    t0 = time.perf_counter()
    for i, p in enumerate(ps):
        for j, q in enumerate(qs):
            b = hbcont.trace(base(3, p=p, q=q), harmonics=1, raise_on_failure=False)
            st = np.asarray(b.stable, dtype=bool)
            ek = np.where(st, b.E_k, np.nan)
            peak[i, j] = np.nanmax(ek)
            low[i, j] = np.nanmax(np.where(b.omega < 1.0, ek, np.nan))
            high[i, j] = np.nanmax(np.where(b.omega > 1.0, ek, np.nan))
    summary["energy_map"] = {"p": ps.tolist(), "q": qs.tolist(), "peak_E_k": peak.tolist(),
                             "peak_E_k_below_1": low.tolist(), "peak_E_k_above_1": high.tolist(),
                             "seconds": round(time.perf_counter() - t0, 1)}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, data, title in zip(axes, (peak, low, high), ("all Omega", "Omega < 1", "Omega > 1")):
        im = ax.imshow(10 * np.log10(data), origin="lower", cmap="viridis", aspect="auto")
        ax.set_xticks(range(qs.size), [f"{q:g}" for q in qs])
        ax.set_yticks(range(ps.size), [f"{p:g}" for p in ps])
        ax.set_xlabel("stiffness exponent q")
        ax.set_ylabel("damping exponent p")
        ax.set_title(f"max E_k over stable solutions, {title} [dB]", fontsize=9)
        for (i, j), v in np.ndenumerate(data):
            ax.text(j, i, f"{10 * np.log10(v):.1f}", ha="center", va="center", color="w", fontsize=7)
        fig.colorbar(im, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(FIG / "design_energy_map.png", dpi=150)
    plt.close(fig)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    FIG.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    summary = {}
    figure_damping(summary)
    figure_q_and_a(summary)
    figure_energy_map(summary)
    summary["seconds"] = round(time.perf_counter() - t0, 1)
    (ROOT / "studies" / "design" / "summary.json").write_text(json.dumps(summary, indent=1))
    print(json.dumps({k: v for k, v in summary.items() if k != "energy_map"}, indent=1))


if __name__ == "__main__":
    main()
