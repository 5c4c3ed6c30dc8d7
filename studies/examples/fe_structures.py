"""Two finite-element structures for the "bring your own system" examples and benchmarks (numpy/scipy only).

* :func:`cantilever` — an Euler–Bernoulli cantilever (cubic Hermite elements, 2 DOFs per
  node: deflection and rotation), clamped at x = 0.  Its stiffness matrix has a condition
  number of about (number of elements)^4: up to some 10^3 elements it is fine in double
  precision, beyond that the FE model itself loses digits.
* :func:`membrane` — a square membrane under tension (bilinear elements, one DOF per node),
  clamped at its edges; condition number about the number of nodes, so it scales to 10^5 DOFs.

Both return sparse (CSR) mass and stiffness matrices.  Run as a script to write the
matrices of the examples to ``.npz``/``.mtx`` files next to this file::

    python3 studies/examples/fe_structures.py
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.io
import scipy.sparse as sp

HERE = Path(__file__).resolve().parent


def _assemble(ke, me, dofs, ndof):
    """COO assembly of equal element matrices ke, me over the element DOF lists ``dofs`` (n_el, d)."""
    d = ke.shape[0]
    rows = np.repeat(dofs, d, axis=1).ravel()
    cols = np.tile(dofs, (1, d)).ravel()
    K = sp.coo_matrix((np.tile(ke.ravel(), dofs.shape[0]), (rows, cols)), shape=(ndof, ndof)).tocsr()
    M = sp.coo_matrix((np.tile(me.ravel(), dofs.shape[0]), (rows, cols)), shape=(ndof, ndof)).tocsr()
    return M, K


def cantilever(elements: int, length: float = 1.0, EI: float = 1.0, rhoA: float = 1.0):
    """Mass and stiffness of a clamped-free beam: DOFs (w_1, theta_1, ..., w_n, theta_n), node 0 clamped.

    The tip deflection is DOF ``2 elements - 2``; the first natural frequency is
    1.8751^2 sqrt(EI / (rhoA L^4)) = 3.5160 for the defaults.
    """
    h = length / elements
    ke = EI / h ** 3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                 [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    me = rhoA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                    [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    dofs = 2 * np.arange(elements)[:, None] + np.arange(4)[None, :]
    M, K = _assemble(ke, me, dofs, 2 * (elements + 1))
    keep = np.arange(2, 2 * (elements + 1))
    return M[keep][:, keep].tocsr(), K[keep][:, keep].tocsr()


def membrane(cells: int, tension: float = 1.0, density: float = 1.0):
    """Mass and stiffness of a unit-square membrane on a cells x cells grid, edges clamped.

    DOFs are the (cells - 1)^2 interior nodes, row after row (node (i, j) at
    ``(i - 1) (cells - 1) + j - 1``, x = j / cells, y = i / cells); the centre node of an even
    ``cells`` is ``membrane_node(cells, 0.5, 0.5)``.  The first natural frequency is
    pi sqrt(2 tension / density) = 4.4429 for the defaults.
    """
    h = 1.0 / cells
    ke = tension / 6.0 * np.array([[4, -1, -2, -1], [-1, 4, -1, -2], [-2, -1, 4, -1], [-1, -2, -1, 4]])
    me = density * h * h / 36.0 * np.array([[4, 2, 1, 2], [2, 4, 2, 1], [1, 2, 4, 2], [2, 1, 2, 4]])
    nodes = np.arange((cells + 1) ** 2).reshape(cells + 1, cells + 1)
    corner = nodes[:-1, :-1].ravel()
    dofs = np.stack([corner, corner + 1, corner + cells + 2, corner + cells + 1], axis=1)
    M, K = _assemble(ke, me, dofs, (cells + 1) ** 2)
    inner = nodes[1:-1, 1:-1].ravel()
    return M[inner][:, inner].tocsr(), K[inner][:, inner].tocsr()


def membrane_node(cells: int, x: float, y: float) -> int:
    """The DOF of the interior node nearest to (x, y) of :func:`membrane`."""
    i = min(max(int(round(y * cells)), 1), cells - 1)
    j = min(max(int(round(x * cells)), 1), cells - 1)
    return (i - 1) * (cells - 1) + (j - 1)


def main():
    """Write the matrices of studies/examples/mdof_fe_beam.toml: a 200-element cantilever."""
    M, K = cantilever(200)
    sp.save_npz(HERE / "fe_beam_M.npz", M)
    scipy.io.mmwrite(str(HERE / "fe_beam_K.mtx"), K)
    print(f"wrote {HERE / 'fe_beam_M.npz'} and {HERE / 'fe_beam_K.mtx'} ({M.shape[0]} DOFs)")


if __name__ == "__main__":
    main()
