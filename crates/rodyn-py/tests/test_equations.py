"""rodyn.equations: the closed-form equations as text — the command line's text, valid Python
whose τ evaluates to RNEA's, the lecture's closed form when SymPy is there, and bad input."""

import ast
import math
import os
import re
import subprocess
import warnings

import numpy as np
import pytest

import rodyn
from conftest import ROOT

#: The lecture's corrected τ1, τ2 of the two-link arm (errata 2, 3; per-link radius, L_i = a_i).
LECTURE = {
    "tau1": "((m1/3 + m2)*a1**2 + m2*a2**2/3 + m2*a1*a2*cos(q2) + (m1*r1**2 + m2*r2**2)/4)*qdd1"
    " + (m2*a2**2/3 + m2*r2**2/4 + m2*a1*a2*cos(q2)/2)*qdd2 - m2*a1*a2*sin(q2)*qd1*qd2"
    " - m2*a1*a2*sin(q2)*qd2**2/2 + (m1/2 + m2)*g*a1*cos(q1) + m2*g*a2*cos(q1 + q2)/2",
    "tau2": "(m2*a2**2/3 + m2*r2**2/4 + m2*a1*a2*cos(q2)/2)*qdd1 + (m2*a2**2/3 + m2*r2**2/4)*qdd2"
    " + m2*a1*a2*sin(q2)*qd1**2/2 + m2*g*a2*cos(q1 + q2)/2",
}


def assignments(text):
    """{name: expression} of the `NAME = EXPR` lines, and {parameter: value} of the comments."""
    lines = [l for l in text.splitlines() if l and not l.startswith("#")]
    exprs = dict(l.split(" = ", 1) for l in lines)
    params = {}
    for l in text.splitlines():
        m = re.match(r"# (\w+) = (\S+)  ", l)
        if m:
            params[m.group(1)] = float(m.group(2))
    return exprs, params


def cli():
    """The newest `rodyn` binary of this checkout's target/, or None."""
    bins = [ROOT / "target" / p / "rodyn" for p in ("debug", "release")]
    bins = [b for b in bins if b.exists()]
    return max(bins, key=lambda b: b.stat().st_mtime) if bins else None


@pytest.mark.parametrize(
    "model,params,what",
    [("two-link", "symbolic", "tau"), ("scara", "symbolic", "all"), ("finger-edu", "numeric", "all")],
)
def test_python_format_is_valid_python(model, params, what):
    text = rodyn.equations(model, params=params, fmt="python", what=what)
    tree = ast.parse(text)
    names = [t.targets[0].id for t in tree.body]
    n = rodyn.load(model).nv
    assert [f"tau{i}" for i in range(1, n + 1)] == [x for x in names if x.startswith("tau")]
    if what == "all":
        assert f"D{n}_{n}" in names and f"g{n}" in names


def test_same_text_as_the_command_line():
    exe = cli()
    if exe is None:
        pytest.skip("no rodyn binary in target/ (cargo build -p rodyn-cli)")
    for args, kw in [
        (["two-link", "--params", "symbolic", "--format", "python"], dict(params="symbolic", fmt="python")),
        (["scara", "--params", "symbolic", "--format", "latex", "--what", "all"], dict(params="symbolic", fmt="latex", what="all")),
        (["finger-edu", "--format", "c", "--what", "all"], dict(fmt="c", what="all")),
        (["two-link", "--steps"], dict(steps=True)),
    ]:
        out = subprocess.run([str(exe), "equations", *args], capture_output=True, text=True, check=True).stdout
        assert rodyn.equations(args[0], **kw) == out, args


@pytest.mark.parametrize("model,params", [("two-link", "symbolic"), ("scara", "symbolic"), ("finger-edu", "numeric")])
def test_python_tau_evaluates_to_rnea(model, params):
    """τ_i of the text, evaluated with `math` at the parameters' listed values, against RNEA."""
    exprs, values = assignments(rodyn.equations(model, params=params, fmt="python"))
    m = rodyn.load(model)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, (3, m.nv))
        env = {"sin": math.sin, "cos": math.cos, **values}
        for i in range(m.nv):
            env[f"q{i + 1}"], env[f"qd{i + 1}"], env[f"qdd{i + 1}"] = q[i], qd[i], qdd[i]
        tau = np.array([eval(exprs[f"tau{i + 1}"], env) for i in range(m.nv)])
        expected = rodyn.rnea(m, q, qd, qdd)
        assert np.max(np.abs(tau - expected)) < 1e-12 * (1 + np.max(np.abs(expected)))


def test_sympy_reads_the_lecture_closed_form():
    sympy = pytest.importorskip("sympy")
    exprs, _ = assignments(rodyn.equations("two-link", params="symbolic", fmt="python", what="all"))
    names = set()
    for e in exprs.values():
        names |= {x for x in re.findall(r"[A-Za-z_]\w*", e) if x not in ("sin", "cos")}
    syms = {x: sympy.Symbol(x) for x in names | {"q1", "q2", "qd1", "qd2", "qdd1", "qdd2"}}
    parsed = {k: sympy.sympify(v, locals=syms) for k, v in exprs.items()}
    for k, lec in LECTURE.items():
        assert sympy.simplify(parsed[k] - sympy.sympify(lec, locals=syms)) == 0, k
    # The Coriolis matrix times q̇ plus D q̈ plus g is τ.
    for i in (1, 2):
        total = parsed[f"g{i}"]
        for c in (1, 2):
            d = parsed[f"D{min(i, c)}_{max(i, c)}"]
            total += d * syms[f"qdd{c}"] + parsed.get(f"C{i}_{c}", 0) * syms[f"qd{c}"]
        assert sympy.simplify(total - parsed[f"tau{i}"]) == 0


def test_generated_code_and_forms():
    best = rodyn.equations("ur5", fmt="rust")
    assert "pub fn tau(q: &[f64; 6], qd: &[f64; 6], qdd: &[f64; 6]) -> [f64; 6]" in best
    assert "// operations: tau:" in best and "from the Newton–Euler" in best
    closed = rodyn.equations("ur5", fmt="c", form="closed")
    assert "void rodyn_tau(const double *q, const double *qd, const double *qdd, double *tau)" in closed
    assert "from the closed form" in closed


def test_a_dh_file_and_a_urdf_with_symbolic_parameters():
    text = rodyn.equations(os.fspath(ROOT / "models" / "puma560.toml"), params="symbolic", what="C")
    assert "# m2 = " in text and text.count("\nC") == 6
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        text = rodyn.equations("double-pendulum", params="symbolic")
    assert any("this model's numbers are used" in str(x.message) for x in w)
    assert issubclass(w[-1].category, rodyn.ModelWarning)
    assert "tau2 = " in text


def test_bad_input():
    with pytest.raises(ValueError, match="no-such-model"):
        rodyn.equations("no-such-model")
    with pytest.raises(FileNotFoundError):
        rodyn.equations(os.fspath(ROOT / "no-such-dir" / "arm.toml"))
    with pytest.raises(ValueError, match="fmt must be one of"):
        rodyn.equations("two-link", fmt="yaml")
    with pytest.raises(ValueError, match="command line"):
        rodyn.equations("two-link", fmt="json")
    with pytest.raises(ValueError, match="what must be one of"):
        rodyn.equations("two-link", what="tau1")
    with pytest.raises(ValueError, match="params must be one of"):
        rodyn.equations("two-link", params="exact")
    with pytest.raises(ValueError, match="form must be one of"):
        rodyn.equations("two-link", fmt="rust", form="fast")
    with pytest.raises(ValueError, match="numeric parameters"):
        rodyn.equations("two-link", params="symbolic", fmt="rust")
    with pytest.raises(ValueError, match="what: all"):
        rodyn.equations("two-link", fmt="c", what="D")
    with pytest.raises(ValueError, match="steps"):
        rodyn.equations("two-link", fmt="c", steps=True)
    with pytest.raises(ValueError, match="use it with rust or c"):
        rodyn.equations("two-link", form="newton-euler")
