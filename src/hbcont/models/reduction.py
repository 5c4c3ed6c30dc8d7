"""Craig–Bampton reduction of a large (sparse) structure onto the DOFs its nonlinear elements act on.

The DOFs of the elements are the boundary b, every other DOF is interior i.  The reduced
coordinates are the boundary DOFs themselves and the amplitudes of ``modes`` fixed-interface
normal modes (plus, with static load correction, the static interior response to the
forcing with the boundary held):

    y = T q,   T = [[I, 0], [Psi, V]],   Psi = -K_ii^-1 K_ib (constraint modes),
    V = [Phi_1 .. Phi_modes, r],   K_ii Phi = w^2 M_ii Phi,   r = K_ii^-1 f_i (M-orthogonalised),

and ``M_r = T^T M T``, ``K_r = T^T K T``, ``C_r = T^T C T``.  Why Craig–Bampton and not modal
truncation with static correction: the boundary DOFs stay physical, so an element acts on
the reduced model exactly as on the full one (grounded, between two DOFs, or along a
direction); the constraint modes make the static (harmonic 0) receptance of the element
coordinates exact, which the mean of a unilateral contact needs; a general damping matrix
is projected, not only modal damping; and the result is an ordinary small
:class:`~hbcont.models.mdof.MDOFModel`, so stability, time integration and shooting work
on it unchanged.  The cost is one sparse factorisation of K_ii, one shift-invert Lanczos
run for the modes and (b + 2) solves, after which the continuation's cost depends on the
reduced size only.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, eigsh, splu

from ..errors import InputError

#: interior blocks up to this size get their fixed-interface modes from a dense eigen-solve
DENSE_EIG_MAX = 600
#: a static load vector whose M-norm after orthogonalisation falls below this fraction of its own is dropped
RESIDUAL_DROP = 1e-10
#: the remedy named when K (or K_ii) is singular
SINGULAR_REMEDY = ("the harmonic balance needs K^-1 (no rigid-body modes): ground the structure with a spring, "
                   "or remove its rigid-body DOFs")


@dataclass(frozen=True)
class Reduction:
    """The Craig–Bampton basis and the reduced matrices.

    Attributes
    ----------
    T : (n, r) array
        ``y = T q``.
    boundary : (b,) int array
        The kept physical DOFs (the first b reduced coordinates).
    M, K : (r, r) arrays
        Reduced mass and stiffness.
    frequencies : (k,) array
        Natural frequencies [rad/s] of the fixed-interface modes kept.
    residuals : int
        Static load vectors added.
    """

    T: np.ndarray
    boundary: np.ndarray
    M: np.ndarray
    K: np.ndarray
    frequencies: np.ndarray
    residuals: int

    def project(self, A) -> np.ndarray:
        """``T^T A T`` of a (sparse or dense) n x n matrix.

        Parameters
        ----------
        A : (n, n) array or sparse matrix

        Returns
        -------
        (r, r) array
        """
        return self.T.T @ np.asarray(A @ self.T)

    def names(self, dof_names=()) -> tuple:
        """Names of the reduced coordinates: the boundary DOFs' (``y<i>`` or the given names), then q1.., r1...

        Parameters
        ----------
        dof_names : sequence of str, optional
            Names of the full model's DOFs.

        Returns
        -------
        tuple of str
        """
        b = [dof_names[i] if dof_names else f"y{i}" for i in self.boundary]
        k = self.frequencies.size
        return tuple(b + [f"q{j + 1}" for j in range(k)] + [f"r{j + 1}" for j in range(self.residuals)])


def _factor(Kii):
    try:
        return splu(sp.csc_matrix(Kii))
    except RuntimeError:
        raise InputError("mdof.K", "singular", SINGULAR_REMEDY) from None


def _fixed_interface_modes(Kii, Mii, lu, modes):
    """The lowest ``modes`` eigenpairs of K_ii Phi = w^2 M_ii Phi, M_ii-normalised."""
    ni = Kii.shape[0]
    modes = min(modes, ni)
    if modes == 0:
        return np.zeros((ni, 0)), np.zeros(0)
    if ni <= DENSE_EIG_MAX:
        w2, Phi = scipy.linalg.eigh(Kii.toarray(), Mii.toarray(), subset_by_index=(0, modes - 1))
    else:
        op = LinearOperator((ni, ni), matvec=lu.solve, dtype=float)
        w2, Phi = eigsh(sp.csr_matrix(Kii), k=modes, M=sp.csr_matrix(Mii), sigma=0.0, which="LM", OPinv=op)
        order = np.argsort(w2)
        w2, Phi = w2[order], Phi[:, order]
    Phi = Phi / np.sqrt(np.einsum("ij,ij->j", Phi, Mii @ Phi))
    return Phi, np.sqrt(np.maximum(w2, 0.0))


def _static_residuals(Mii, lu, Phi, loads):
    """K_ii^-1 g_i of each load, M-orthogonalised against Phi and each other, M-normalised."""
    V = [Phi[:, j] for j in range(Phi.shape[1])]
    out = []
    for g in loads:
        r = lu.solve(np.asarray(g, dtype=float))
        size = np.sqrt(r @ (Mii @ r))
        if not size > 0:
            continue
        for _ in range(2):                          # twice: Gram–Schmidt in the M inner product
            for v in V + out:
                r = r - v * (v @ (Mii @ r))
        norm = np.sqrt(max(r @ (Mii @ r), 0.0))
        if norm > RESIDUAL_DROP * size:
            out.append(r / norm)
    return np.array(out).T.reshape(Mii.shape[0], len(out))


def craig_bampton(M, K, boundary, modes: int, loads=()) -> Reduction:
    """Reduce (M, K) onto the boundary DOFs and ``modes`` fixed-interface modes.

    Parameters
    ----------
    M, K : (n, n) sparse or dense matrices
        Symmetric; M positive definite.
    boundary : sequence of int
        The DOFs kept physical (those the nonlinear elements act on).
    modes : int
        Fixed-interface modes kept (fewer when the interior is smaller).
    loads : sequence of (n,) real arrays
        Static load correction: the interior static response to each (boundary held) joins the basis.

    Returns
    -------
    Reduction

    Raises
    ------
    InputError
        K_ii singular (a structure with rigid-body modes that the boundary does not hold).

    Examples
    --------
    >>> import numpy as np
    >>> from hbcont.models.reduction import craig_bampton
    >>> K = np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    >>> red = craig_bampton(np.eye(3), K, [0], modes=2)            # all interior modes: exact
    >>> bool(np.allclose(np.linalg.inv(red.K)[0, 0], np.linalg.inv(K)[0, 0]))
    True
    """
    M, K = sp.csr_matrix(M), sp.csr_matrix(K)
    n = M.shape[0]
    b = np.unique(np.asarray(boundary, dtype=int))
    i = np.setdiff1d(np.arange(n), b)
    Kii, Mii = K[i][:, i], M[i][:, i]
    if i.size == 0:
        T = np.eye(n)
        return Reduction(T, b, M.toarray(), K.toarray(), np.zeros(0), 0)
    lu = _factor(Kii)
    Psi = -lu.solve(K[i][:, b].toarray())
    Phi, w = _fixed_interface_modes(Kii, Mii, lu, modes)
    R = _static_residuals(Mii, lu, Phi, [np.asarray(g)[i] for g in loads])
    V = np.hstack([Phi, R])
    T = np.zeros((n, b.size + V.shape[1]))
    T[b, np.arange(b.size)] = 1.0
    T[i, :b.size] = Psi
    T[i, b.size:] = V
    Mr, Kr = T.T @ np.asarray(M @ T), T.T @ np.asarray(K @ T)
    return Reduction(T, b, 0.5 * (Mr + Mr.T), 0.5 * (Kr + Kr.T), w, R.shape[1])


__all__ = ["Reduction", "craig_bampton", "SINGULAR_REMEDY"]
