"""A validated ``[mdof]`` section -> an :class:`~hbcont.models.mdof.MDOFModel`: laws, damping, reduction, outputs.

The section comes from :mod:`hbcont.mdof_keys` (matrices already read and checked).  Here the
element laws are built (:mod:`hbcont.models.nonlinear`, :mod:`hbcont.models.laws`, user laws
loaded from ``object = "file.py:name"``), the damping is formed (a matrix, Rayleigh
``alpha M + beta K``, or modal ratios), K is checked for rigid-body modes, and a structure
of more than ``AUTO_REDUCE_ABOVE`` DOFs (or one with ``reduction.method = "craig-bampton"``)
is reduced onto its element DOFs (:mod:`hbcont.models.reduction`).
"""
from __future__ import annotations

import importlib
import importlib.util
from pathlib import Path

import numpy as np
import scipy.linalg
import scipy.sparse as sp

from ..errors import InputError
from .laws import Gap, Jenkins, TanhFriction
from .user_law import UserLaw
from .mdof import Element, MDOFModel
from .nonlinear import Cubic, PowerLaw
from .reduction import SINGULAR_REMEDY, craig_bampton

#: reduction "auto" keeps every DOF up to this size (the stability problem grows with the DOF count)
AUTO_REDUCE_ABOVE = 100
#: reduction "none" refuses structures larger than this (dense receptances at every harmonic and frequency)
FULL_DOF_MAX = 5000


def _import(name, spec: str):
    """The object ``file.py:attr`` or ``package.module:attr`` names."""
    where, _, attr = spec.rpartition(":")
    try:
        if where.endswith(".py"):
            loader = importlib.util.spec_from_file_location(f"hbcont_user_law_{Path(where).stem}", where)
            module = importlib.util.module_from_spec(loader)
            loader.loader.exec_module(module)
        else:
            module = importlib.import_module(where)
        return getattr(module, attr)
    except Exception as exc:        # the user's code: any failure to load it is bad input
        raise InputError(name, spec, f"could not load it ({type(exc).__name__}: {exc})") from None


def build_law(name: str, e: dict):
    """The law object of a validated element table.

    Parameters
    ----------
    name : str
        ``"mdof.element[i]"`` (for messages).
    e : dict
        From :func:`hbcont.mdof_keys.element`.

    Returns
    -------
    ForceLaw

    Raises
    ------
    InputError
        A user law that cannot be loaded or does not behave (named ``<name>.law`` / ``.object``).
    """
    law, p = e["law"], e["params"]
    try:
        if not isinstance(law, str):
            return UserLaw(law)
        if law == "python":
            obj = _import(f"{name}.object", p["object"])
            if isinstance(obj, type) or (p["parameters"] and callable(obj)):
                obj = obj(**p["parameters"])
            return UserLaw(obj, name=p["object"].rpartition(":")[2])
        return {"power": lambda: PowerLaw(p["coefficient"], p["exponent"]),
                "cubic": lambda: Cubic(p["coefficient"]),
                "gap": lambda: Gap(p["stiffness"], p["gap"], p["two_sided"]),
                "tanh-friction": lambda: TanhFriction(p["coefficient"], p["epsilon"]),
                "jenkins": lambda: Jenkins(p["stiffness"], p["limit"])}[law]()
    except InputError as exc:
        if exc.field.startswith(name):
            raise
        raise InputError(f"{name}.{exc.field}", exc.value, exc.allowed) from None
    except TypeError as exc:        # a user class that does not take these parameters
        raise InputError(f"{name}.parameters", p.get("parameters"), f"the object does not take them ({exc})") \
            from None


def _dense(A):
    return A.toarray() if sp.issparse(A) else np.asarray(A, dtype=float)


def modal_damping_matrix(M, K, zetas) -> np.ndarray:
    """``C = M Phi diag(2 zeta_r w_r) Phi^T M`` (Phi mass-normalised), zeta_r for mode r, the last for the rest.

    Parameters
    ----------
    M, K : (n, n) arrays
        Symmetric, M positive definite.
    zetas : sequence of float
        Damping ratios of the lowest modes, in order of frequency.

    Returns
    -------
    (n, n) array
    """
    w2, Phi = scipy.linalg.eigh(K, M)
    z = np.array([zetas[min(r, len(zetas) - 1)] for r in range(w2.size)])
    MP = M @ Phi
    return (MP * (2.0 * z * np.sqrt(np.maximum(w2, 0.0)))) @ MP.T


def _damping(section, M, K, project=None):
    kind, value = section["damping"]
    if kind == "matrix":
        return _dense(value) if project is None else project(value)
    if kind == "rayleigh":
        return value[0] * M + value[1] * K
    if kind == "modal":
        return modal_damping_matrix(M, K, value)
    return np.zeros_like(M)


def _directions(section, n):
    dirs = []
    for e in section["elements"]:
        c = np.zeros(n)
        for i, v in e["direction"].items():
            c[i] = v
        dirs.append(c)
    return dirs


def _outputs(outputs, names, n):
    """DOF indices of ``analysis.outputs`` (indices or names) and their names."""
    if not outputs:
        return [], ()
    idx = []
    for o in outputs:
        if isinstance(o, str):
            if o not in names:
                raise InputError("analysis.outputs", o, f"use DOF indices 0..{n - 1} or names {list(names)}")
            idx.append(names.index(o))
        elif o >= n:
            raise InputError("analysis.outputs", o, f"use DOF indices 0..{n - 1}")
        else:
            idx.append(int(o))
    return idx, tuple(names[i] if names else f"y{i}" for i in idx)


def _check_nonsingular(K):
    if np.linalg.matrix_rank(K) < K.shape[0]:
        raise InputError("mdof.K", f"singular (rank {np.linalg.matrix_rank(K)} < {K.shape[0]})", SINGULAR_REMEDY)


def mdof_model(section: dict, outputs=None, name: str = "mdof") -> MDOFModel:
    """The model of a validated ``[mdof]`` section (reduced when large).

    Parameters
    ----------
    section : dict
        ``Config.sections["mdof"]``.
    outputs : list, optional
        ``analysis.outputs``: DOF indices or names.
    name : str
        The model name stored with branches (default ``"mdof"``).

    Returns
    -------
    MDOFModel
        Every DOF kept, or the Craig–Bampton model onto the element DOFs (its outputs the rows
        of the reduction basis at the chosen DOFs).

    Raises
    ------
    InputError
        A singular K, a bad user law, an output DOF out of range, a structure too large for
        ``reduction.method = "none"``.
    """
    n, red = section["n"], section["reduction"]
    out_idx, out_names = _outputs(outputs, section["dof_names"], n)
    laws = [build_law(f"mdof.element[{i}]", e) for i, e in enumerate(section["elements"])]
    dirs = _directions(section, n)
    f = section["force"] * section["force_scale"]
    method = red["method"]
    if method == "auto":
        method = "craig-bampton" if n > AUTO_REDUCE_ABOVE else "none"
    if method == "none":
        if n > FULL_DOF_MAX:
            raise InputError("mdof.reduction.method", "none", f"{n} DOFs are too many to keep (at most {FULL_DOF_MAX})"
                             '; use "craig-bampton"')
        M, K = _dense(section["M"]), _dense(section["K"])
        _check_nonsingular(K)
        C = _damping(section, M, K)
        rows = np.eye(n)[out_idx].reshape(len(out_idx), n)
        names = section["dof_names"]
    else:
        boundary = sorted({i for e in section["elements"] for i in e["direction"]})
        loads = [g for g in (f.real, f.imag) if np.any(g)] if red["static_load"] else []
        r = craig_bampton(section["M"], section["K"], boundary, red["modes"], loads)
        _check_nonsingular(r.K)
        M, K = r.M, r.K
        C = _damping(section, M, K, r.project)
        dirs = [r.T.T @ c for c in dirs]
        f = r.T.T @ f
        rows = r.T[out_idx].reshape(len(out_idx), M.shape[0])
        names = r.names(section["dof_names"])
    elements = tuple(Element(law, tuple(float(v) for v in c), e["on"])
                     for law, c, e in zip(laws, dirs, section["elements"]))
    return MDOFModel(M=M, C=C, K=K, elements=elements, force=f, name=name, dof_names=tuple(names),
                     outputs=rows, output_names=out_names)


def with_outputs(model: MDOFModel, outputs) -> MDOFModel:
    """A bundled model (Duffing, two-DOF) with the ``analysis.outputs`` rows attached.

    Parameters
    ----------
    model : MDOFModel
    outputs : list or None
        DOF indices or names.

    Returns
    -------
    MDOFModel
        ``model`` itself when there are no outputs.

    Raises
    ------
    InputError
        An output that is not a DOF of the model.
    """
    if not outputs:
        return model
    n = model.ndof
    idx, names = _outputs(outputs, tuple(model.dof_names), n)
    return MDOFModel(M=model.M, C=model.C, K=model.K, elements=model.elements, force=model.force, name=model.name,
                     dof_names=model.dof_names, outputs=np.eye(n)[idx], output_names=names)


__all__ = ["mdof_model", "with_outputs", "build_law", "modal_damping_matrix", "AUTO_REDUCE_ABOVE"]
