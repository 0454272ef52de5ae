"""rodyn.Model's properties against Pinocchio's joints.txt and bodies.csv, the loaders, and the
package's documentation (docstrings, type stubs covering every public name)."""

import ast
import csv
import pathlib

import numpy as np

import rodyn
from conftest import ROBOTS, ROOT


def pinocchio_joints(fx):
    with open(fx.dir / "joints.txt") as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def test_joints_match_pinocchio(fx):
    joints = pinocchio_joints(fx)
    m = fx.model
    assert m.nv == len(joints) == fx.n
    assert m.joint_names == [j["name"] for j in joints]
    names = m.joint_names
    parents = [None if j["parent"] == "universe" else names.index(j["parent"]) for j in joints]
    assert m.parents == parents
    types = ["prismatic" if "JointModelP" in j["pinocchio_type"] else "revolute" for j in joints]
    assert m.joint_types == types
    for lim, j in zip(m.limits, joints):
        if j["continuous"] == "1":
            assert lim is None
        else:
            assert lim == (float(j["lower"]), float(j["upper"]))


def test_masses_match_pinocchio(fx):
    with open(fx.dir / "bodies.csv") as f:
        rows = list(csv.DictReader(f))
    np.testing.assert_allclose(fx.model.masses, [float(r["mass"]) for r in rows], rtol=1e-12)
    assert fx.model.masses.shape == (fx.n,)


def test_gravity_and_repr(ur5):
    np.testing.assert_array_equal(ur5.gravity, [0.0, 0.0, -9.81])
    assert not ur5.gravity.flags.writeable  # the model is immutable
    assert repr(ur5) == "<rodyn.Model 'ur5': nv=6 (6 revolute, 0 prismatic), gravity=[0.0, 0.0, -9.81] m/s²>"
    panda = rodyn.load("panda")
    assert "nv=9 (7 revolute, 2 prismatic)" in repr(panda)
    assert ur5.name == "ur5" and ur5.warnings == []


def test_bundled_models_and_paths():
    models = rodyn.models()
    assert list(models)[:3] == ["two-link", "scara", "ur5"] and "panda" in models
    for name in models:
        m = rodyn.load(name)
        assert m.nv == len(m.joint_names) > 0
    two = rodyn.load("two-link")
    assert two.nv == 2 and two.joint_names == ["shoulder", "elbow"]
    np.testing.assert_array_equal(two.gravity, [0.0, -9.81, 0.0])
    # by name, by path (str or PathLike), by the explicit loaders: the same robot
    q = np.linspace(-1, 1, 6)
    urdf = ROBOTS["ur5_robot"]
    for m in (rodyn.load(str(urdf)), rodyn.load(urdf), rodyn.Model.from_urdf(str(urdf))):
        np.testing.assert_array_equal(rodyn.crba(m, q), rodyn.crba(rodyn.load("ur5"), q))
    dh = rodyn.Model.from_dh(ROOT / "models" / "two-link.toml")
    np.testing.assert_array_equal(rodyn.gravity(dh, [0.3, -0.5]), rodyn.gravity(two, [0.3, -0.5]))


def test_lecture_two_link_closed_form():
    """The lecture's two-link arm: gravity torques in closed form (links of mass m_i and
    length l_i with the centre of mass at l_i / 2, gravity along -y)."""
    m = rodyn.load("two-link")
    q1, q2 = 0.3, -0.5
    m1, m2, l1, l2, g = 2.0, 1.2, 1.0, 0.7, 9.81
    c1, c12 = np.cos(q1), np.cos(q1 + q2)
    want = [(m1 / 2 + m2) * g * l1 * c1 + m2 * g * l2 / 2 * c12, m2 * g * l2 / 2 * c12]
    np.testing.assert_allclose(rodyn.gravity(m, [q1, q2]), want, rtol=1e-12)


def test_every_public_name_is_documented_and_typed():
    public = set(rodyn.__all__)
    assert public == {n for n in dir(rodyn) if not n.startswith("_")} - {"annotations"} | {"__version__"}
    for name in public - {"__version__"}:
        obj = getattr(rodyn, name)
        assert obj.__doc__ and len(obj.__doc__) > 20, name
    for fname in ("rnea", "aba", "crba", "coriolis_matrix", "gravity", "kinetic_energy"):
        doc = getattr(rodyn, fname).__doc__
        assert "(N, n)" in doc or "(N,)" in doc, fname
    pkg = pathlib.Path(rodyn.__file__).parent
    assert (pkg / "py.typed").exists()
    stub = ast.parse((pkg / "__init__.pyi").read_text())
    stubbed = set()
    for node in stub.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            stubbed.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            stubbed |= {t.id for t in targets if isinstance(t, ast.Name)}
    assert public <= stubbed, public - stubbed
    classes = {n.name: n for n in stub.body if isinstance(n, ast.ClassDef)}
    members = {f.name for f in classes["Model"].body if isinstance(f, ast.FunctionDef)}
    real = {n for n in dir(rodyn.Model) if not n.startswith("_")}
    assert real <= members, real - members
    members = {f.name for f in classes["LagrangeEulerTerms"].body if isinstance(f, ast.FunctionDef)}
    assert {n for n in dir(rodyn.LagrangeEulerTerms) if not n.startswith("_")} <= members


def test_version():
    assert rodyn.__version__ == "0.1.0"
