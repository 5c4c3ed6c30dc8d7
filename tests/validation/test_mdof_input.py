"""``model = "mdof"`` input: the inline route against the bundled models, files, Python, reduction, bad input.

* The inline matrices of Duffing and of the two-DOF chain reproduce ``model = "duffing"`` and
  ``model = "two-dof"`` (same branch to round-off).
* The same matrices from ``.npy``, ``.npz``, ``.mtx`` and ``.mat`` files, and from
  ``hbcont.MDOFSystem``, give the same solution as inline TOML.
* A Craig–Bampton-reduced FE cantilever with a grounded cubic spring at the tip against the
  same beam with every DOF kept (``reduction.method = "none"``): amplitudes to 1e-6.
* Bad input through the real command line: exit 2, one line naming the key.
"""
from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp

import hbcont

EXAMPLES = Path(__file__).resolve().parents[2] / "studies" / "examples"
sys.path.insert(0, str(EXAMPLES))
from fe_structures import cantilever  # noqa: E402

ISSUE_TOML = (EXAMPLES / "mdof_gap.toml").read_text(encoding="utf-8")


def same_branch(a, b, rtol=1e-12):
    assert len(a) == len(b), (len(a), len(b))
    np.testing.assert_allclose(a.omega, b.omega, rtol=rtol, atol=0)
    np.testing.assert_allclose(a.coefficients, b.coefficients, rtol=rtol, atol=rtol * np.max(np.abs(b.coefficients)))


def test_inline_matrices_reproduce_duffing_and_two_dof():
    duff = hbcont.load_config(EXAMPLES / "duffing.toml")
    d = duff.sections["duffing"]
    own = hbcont.MDOFSystem([[d["mass"]]], [[d["damping"]]], [[d["stiffness"]]],
                            [{"law": "cubic", "dof": 0, "coefficient": d["cubic"]}], [d["force"]])
    kw = dict(harmonics=3, omega_min=0.5, omega_max=3.0, stability=False)
    same_branch(hbcont.trace(own, **kw), hbcont.trace(duff, **kw))
    two = hbcont.load_config(EXAMPLES / "two_dof.toml")
    t = two.sections["two-dof"]
    M = np.diag([t["m1"], t["m2"]])
    C = np.array([[t["c1"] + t["c2"], -t["c2"]], [-t["c2"], t["c2"]]])
    K = np.array([[t["k1"] + t["k2"], -t["k2"]], [-t["k2"], t["k2"]]])
    own = hbcont.MDOFSystem(M, C, K, [{"law": "cubic", "dof": 0, "coefficient": t["cubic"]}],
                            [t["force1"], t["force2"]])
    kw = dict(harmonics=3, omega_min=0.3, omega_max=2.5, stability=False)
    same_branch(hbcont.trace(own, **kw), hbcont.trace(two, **kw))


def test_matrix_files_and_python_give_the_inline_solution(tmp_path):
    M, C, K = np.eye(2), np.array([[0.04, -0.02], [-0.02, 0.04]]), np.array([[2.0, -1.0], [-1.0, 1.0]])
    np.save(tmp_path / "M.npy", M)
    np.savez(tmp_path / "model.npz", C=C)
    scipy.io.mmwrite(str(tmp_path / "K.mtx"), sp.csr_matrix(K))
    scipy.io.savemat(tmp_path / "K.mat", {"K": K})
    text = ISSUE_TOML.replace("harmonics = 9", "harmonics = 3")
    ref = hbcont.solve(hbcont.config.config_from_text(text), 0.5, stability=False)
    variants = {"npy+npz+mtx": text.replace("M = [[1.0, 0.0], [0.0, 1.0]]", 'M = "M.npy"')
                .replace("C = [[0.04, -0.02], [-0.02, 0.04]]", 'C = "model.npz:C"')
                .replace("K = [[2.0, -1.0], [-1.0, 1.0]]", 'K = "K.mtx"'),
                "mat": text.replace("K = [[2.0, -1.0], [-1.0, 1.0]]", 'K = "K.mat"')}
    for name, body in variants.items():
        path = tmp_path / f"{name}.toml"
        path.write_text(body, encoding="utf-8")
        got = hbcont.solve(path, 0.5, stability=False)
        np.testing.assert_allclose(got.coefficients, ref.coefficients, rtol=0, atol=1e-13, err_msg=name)
    elements = [{"law": "cubic", "dof": 0, "coefficient": 0.5}, {"law": "gap", "dof": 1, "gap": 0.05,
                                                                 "stiffness": 10.0}]
    py = hbcont.MDOFSystem(sp.csr_matrix(M), C, K, elements, [0.1, 0.0], harmonics=3, omega_min=0.5,
                           omega_max=2.0)
    np.testing.assert_allclose(hbcont.solve(py, 0.5, stability=False).coefficients, ref.coefficients,
                               rtol=0, atol=1e-13)


def test_reduced_fe_beam_equals_the_full_beam():
    """Craig-Bampton (20 modes + static load vector) onto the tip DOF against all 60 DOFs kept."""
    M, K = cantilever(30)
    tip = M.shape[0] - 2
    elements = [{"law": "cubic", "dof": tip, "coefficient": 50.0}]
    common = dict(rayleigh=(0.0, 2e-3), harmonics=5, omega_min=2.5, omega_max=6.0)
    full = hbcont.MDOFSystem(M.toarray(), None, K.toarray(), elements, {tip: 0.05}, reduction={"method": "none"},
                             **common)
    red = hbcont.MDOFSystem(M, None, K, elements, {tip: 0.05}, reduction={"method": "craig-bampton"}, **common)
    assert hbcont.build_system(red).model.ndof < 25 < hbcont.build_system(full).model.ndof
    for omega in (3.0, 3.6, 4.5):
        a = hbcont.solve(full, omega, stability=False)
        b = hbcont.solve(red, omega, stability=False)
        assert len(a) == len(b)
        np.testing.assert_allclose(b.amplitude, a.amplitude, rtol=1e-6, atol=0, err_msg=f"Omega = {omega}")


def _replace(old, new):
    assert old in ISSUE_TOML, old
    return ISSUE_TOML.replace(old, new)


#: name -> (config text, the key the one-line message must name)
BAD = {
    "non-square M": (_replace("M = [[1.0, 0.0], [0.0, 1.0]]", "M = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]"), "mdof.M"),
    "non-symmetric K": (_replace("K = [[2.0, -1.0], [-1.0, 1.0]]", "K = [[2.0, -1.0], [-0.5, 1.0]]"), "mdof.K"),
    "singular K": (_replace("K = [[2.0, -1.0], [-1.0, 1.0]]", "K = [[1.0, -1.0], [-1.0, 1.0]]"), "mdof.K"),
    "DOF out of range": (_replace("dof = 1", "dof = 2"), "mdof.element[1].dof"),
    "missing file": (_replace("M = [[1.0, 0.0], [0.0, 1.0]]", 'M = "nothere.npy"'), "mdof.M"),
    "not a matrix": (_replace("M = [[1.0, 0.0], [0.0, 1.0]]", 'M = "vector.npy"'), "mdof.M"),
    "not a .npy file": (_replace("M = [[1.0, 0.0], [0.0, 1.0]]", 'M = "junk.npy"'), "mdof.M"),
    "unknown law": (_replace('law = "gap"', 'law = "gapp"'), "mdof.element[1].law"),
    "unknown element key": (_replace("stiffness = 10.0", "stifness = 10.0"), "mdof.element[1].stifness"),
    "force length": (_replace("force = [0.1, 0.0]", "force = [0.1]"), "mdof.force"),
    "negative contact stiffness": (_replace("stiffness = 10.0", "stiffness = -10.0"), "mdof.element[1].stiffness"),
    "two placements": (_replace("dof = 1", "dof = 1\nbetween = [0, 1]"), "mdof.element[1]"),
    "output out of range": (_replace("omega_max = 2.0", "omega_max = 2.0\noutputs = [5]"), "analysis.outputs"),
}


#: the cases also run through the command line (subprocesses are slow to start; the rest runs in-process)
CLI = ("non-symmetric K", "missing file", "unknown law", "DOF out of range")


@pytest.fixture(scope="module")
def bad_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("mdof-bad")
    np.save(root / "vector.npy", np.zeros(3))
    (root / "junk.npy").write_text("not numpy", encoding="utf-8")
    return root


@pytest.mark.parametrize("name", list(BAD))
def test_bad_mdof_input_raises_one_line_naming_the_key(bad_dir, name):
    cfg = bad_dir / f"{abs(hash(name))}.toml"
    cfg.write_text(BAD[name][0], encoding="utf-8")
    with pytest.raises(hbcont.InputError) as exc:
        hbcont.build_system(cfg)
    text = str(exc.value)
    assert len(text.splitlines()) == 1 and text.startswith(BAD[name][1]), text


@pytest.fixture(scope="module")
def bad_runs(bad_dir):
    root = bad_dir

    def run(item):
        i, (name, (text, _)) = item
        cfg = root / f"case{i}.toml"
        cfg.write_text(text, encoding="utf-8")
        p = subprocess.run([sys.executable, "-m", "hbcont.cli", "trace", str(cfg), "-o", str(root / f"o{i}.h5")],
                           capture_output=True, text=True, cwd=root, timeout=300)
        return name, (p.returncode, p.stderr)

    with ThreadPoolExecutor(max_workers=4) as pool:
        return dict(pool.map(run, enumerate((k, BAD[k]) for k in CLI)))


@pytest.mark.parametrize("name", CLI)
def test_bad_mdof_input_exits_2_with_one_line_naming_the_key(bad_runs, name):
    rc, err = bad_runs[name]
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1, (rc, err)
    assert BAD[name][1] in lines[0] and "Traceback" not in err, lines[0]


def test_outputs_store_the_chosen_dofs():
    """analysis.outputs: amplitude_<name> per chosen DOF (NLvib 02's x2 beside x1)."""
    cfg = hbcont.load_config(EXAMPLES / "mdof_cubic_nlvib02.toml")
    b = hbcont.trace(cfg, harmonics=3, stability=False)
    model = hbcont.build_model(cfg)
    # the first harmonic of x2 from the element coordinates: u1 = x1 - x2 (element 1)
    c = b.coefficients
    nb = 7
    x1 = c[:, 1] - 1j * c[:, 2]
    x2 = x1 - (c[:, nb + 1] - 1j * c[:, nb + 2])
    np.testing.assert_allclose(b.arrays["amplitude_x2"], np.abs(x2), rtol=1e-10)
    np.testing.assert_allclose(b.amplitude, b.arrays["amplitude_x1"], rtol=0)
    assert model.ndof == 2


def test_mdof_system_through_sweep_and_fold_curves_equals_duffing():
    """The Python route through sweep and fold_curves (force_scale against duffing.force) gives Duffing's results."""
    own = hbcont.MDOFSystem([[1.0]], [[0.04]], [[1.0]], [{"law": "cubic", "dof": 0, "coefficient": 1.0}], [0.3],
                            harmonics=1, omega_min=0.5, omega_max=3.0)
    duff = {"model": "duffing", "duffing": {"damping": 0.04, "cubic": 1.0, "force": 0.3},
            "analysis": {"harmonics": 1, "omega_min": 0.5, "omega_max": 3.0}}
    a = hbcont.sweep(own, direction="up", step=0.05, stability=False)
    b = hbcont.sweep(duff, direction="up", step=0.05, stability=False)
    same_branch(a, b)
    fa = hbcont.fold_curves(own, "mdof.force_scale", (0.5, 1.5), seeds=1)
    fb = hbcont.fold_curves(duff, "duffing.force", (0.15, 0.45), seeds=1)
    assert len(fa) == len(fb) == 2
    for x, y in zip(fa, fb):
        np.testing.assert_allclose(x.omega[[0, -1]], y.omega[[0, -1]], rtol=1e-8)
        np.testing.assert_allclose(0.3 * np.asarray(x.arrays["param_value"])[[0, -1]],
                                   np.asarray(y.arrays["param_value"])[[0, -1]], rtol=1e-12)
