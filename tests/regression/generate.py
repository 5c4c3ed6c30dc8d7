"""Write the regression references: ``python tests/regression/generate.py [CASE ...]``.

Run it only when a change is *meant* to alter a case's numbers, and say in the commit why.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import hbcont  # noqa: E402
from cases import CASES  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"


def main(names):
    DATA.mkdir(exist_ok=True)
    for name in names or CASES:
        t0 = time.perf_counter()
        branches = CASES[name]()
        hbcont.save(list(branches.values()), DATA / f"{name}.h5")
        sizes = ", ".join(f"{k} {len(b)}" for k, b in branches.items())
        print(f"{name}: {sizes} points ({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main(sys.argv[1:])
