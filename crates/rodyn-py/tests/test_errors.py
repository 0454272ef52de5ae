"""Every bad input raises a Python exception with rodyn's message: wrong shapes, NaN/inf, bad
values, missing/malformed/invalid model files, unknown names. Never a crash."""

import warnings

import numpy as np
import pytest

import rodyn

DH_LINK = """name = "arm"
convention = "standard"
gravity = [0.0, 0.0, -9.81]
[[links]]
joint = "revolute"
a = 1.0
alpha = 0.0
d = 0.0
theta = 0.0
{body}
"""


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


Z6 = np.zeros(6)


@pytest.mark.parametrize(
    "args, message",
    [
        ((np.zeros(5), Z6, Z6), r"q: expected shape \(6,\) for one state or \(N, 6\) for N states .*got \(5,\)"),
        ((np.zeros(7), Z6, Z6), r"got \(7,\)"),
        ((np.zeros((4, 5)), np.zeros((4, 5)), np.zeros((4, 5))), r"q: .*got \(4, 5\)"),
        ((np.zeros((2, 3, 6)),) * 3, r"q: .*got \(2, 3, 6\)"),
        ((np.float64(0.0), Z6, Z6), r"q: .*got \(\)"),
        ((Z6, np.zeros(5), Z6), r"qd: shape \(5,\) does not match q's \(6,\)"),
        ((Z6, Z6, np.zeros((1, 6))), r"qdd: shape \(1, 6\) does not match q's \(6,\)"),
        ((np.zeros((3, 6)), np.zeros((4, 6)), np.zeros((3, 6))), r"qd: shape \(4, 6\) does not match q's \(3, 6\)"),
        ((Z6, Z6, np.zeros((2, 6))), r"qdd: shape \(2, 6\) does not match"),
        ((["a"] * 6, Z6, Z6), "q: cannot be read as an array of numbers"),
        (([[0.0] * 6, [0.0] * 5], Z6, Z6), "q: cannot be read as an array of numbers"),
    ],
)
def test_wrong_shapes(ur5, args, message):
    with pytest.raises(ValueError, match=message):
        rodyn.rnea(ur5, *args)


FUNCTIONS = [
    (rodyn.rnea, ("q", "qd", "qdd")),
    (rodyn.aba, ("q", "qd", "tau")),
    (rodyn.forward_dynamics_cholesky, ("q", "qd", "tau")),
    (rodyn.crba, ("q",)),
    (rodyn.mass_matrix_inverse, ("q",)),
    (rodyn.coriolis_matrix, ("q", "qd")),
    (rodyn.gravity, ("q",)),
    (rodyn.nonlinear_effects, ("q", "qd")),
    (rodyn.kinetic_energy, ("q", "qd")),
    (rodyn.potential_energy, ("q",)),
    (rodyn.lagrange_euler_terms, ("q", "qd", "qdd")),
]


@pytest.mark.parametrize("f, names", FUNCTIONS, ids=[f.__name__ for f, _ in FUNCTIONS])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_inputs(ur5, f, names, bad):
    for which, name in enumerate(names):
        # one state
        args = [np.full(6, 0.1) for _ in names]
        args[which][4] = bad
        with pytest.raises(ValueError, match=rf"{name}\[4\] is not finite: (NaN|inf|-inf)"):
            f(ur5, *args)
        # a batch: the message names the state and the joint
        args = [np.full((10, 6), 0.1) for _ in names]
        args[which][7, 2] = bad
        with pytest.raises(ValueError, match=rf"{name}\[7, 2\] is not finite"):
            f(ur5, *args)


@pytest.mark.parametrize("f, names", FUNCTIONS, ids=[f.__name__ for f, _ in FUNCTIONS])
def test_every_function_checks_shapes(ur5, f, names):
    with pytest.raises(ValueError, match=r"q: expected shape \(6,\)"):
        f(ur5, *[np.zeros(3)] * len(names))
    if len(names) > 1:
        with pytest.raises(ValueError, match=rf"{names[-1]}: shape \(2, 6\) does not match q's \(3, 6\)"):
            f(ur5, *[np.zeros((3, 6))] * (len(names) - 1), np.zeros((2, 6)))


def test_not_a_model(ur5):
    with pytest.raises(TypeError):
        rodyn.rnea("ur5", Z6, Z6, Z6)
    with pytest.raises(TypeError):
        rodyn.rnea(ur5, Z6, Z6)


def test_missing_files(tmp_path):
    missing = tmp_path / "nope.urdf"
    with pytest.raises(FileNotFoundError, match="nope.urdf: cannot read the file"):
        rodyn.Model.from_urdf(missing)
    with pytest.raises(FileNotFoundError, match="nope.toml"):
        rodyn.Model.from_dh(str(tmp_path / "nope.toml"))
    with pytest.raises(FileNotFoundError, match="nope.urdf"):
        rodyn.load(str(missing))


def test_unknown_bundled_name():
    with pytest.raises(ValueError, match=r"model `ur6`: not a bundled model \(two-link, .*ur5"):
        rodyn.load("ur6")


def test_malformed_urdf(tmp_path):
    p = write(tmp_path, "bad.urdf", "<robot name='x'><link name='a'>")
    with pytest.raises(ValueError, match="bad.urdf"):
        rodyn.Model.from_urdf(p)
    with pytest.raises(ValueError, match="bad.urdf"):
        rodyn.load(str(p))


def test_unsupported_joint(tmp_path):
    p = write(
        tmp_path,
        "float.urdf",
        """<robot name="f"><link name="a"/><link name="b"><inertial><mass value="1"/>
           <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
           <joint name="free_joint" type="floating"><parent link="a"/><child link="b"/></joint></robot>""",
    )
    with pytest.raises(ValueError, match="unsupported joint type `floating` for joint `free_joint`"):
        rodyn.Model.from_urdf(p)


def test_malformed_and_invalid_dh(tmp_path):
    p = write(tmp_path, "syntax.toml", "name = \n[[links]")
    with pytest.raises(ValueError, match="syntax.toml"):
        rodyn.Model.from_dh(p)
    p = write(tmp_path, "neg.toml", DH_LINK.format(body="mass = -1.0\ncom = [0.0, 0.0, 0.0]\ninertia = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]"))
    with pytest.raises(ValueError, match=r"neg.toml.*mass.*-1"):
        rodyn.Model.from_dh(p)
    p = write(tmp_path, "asym.toml", DH_LINK.format(body="mass = 1.0\ncom = [0.0, 0.0, 0.0]\ninertia = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"))
    with pytest.raises(ValueError, match=r"asym.toml.*symmetric"):
        rodyn.Model.from_dh(p)


def test_loader_warnings_go_through_the_warnings_module(tmp_path):
    # Principal moments 1, 1, 3 break the triangle inequality: loads, with a warning.
    p = write(tmp_path, "puma.toml", DH_LINK.format(body="mass = 1.0\ncom = [0.0, 0.0, 0.0]\ninertia = [1.0, 1.0, 3.0, 0.0, 0.0, 0.0]"))
    with pytest.warns(rodyn.ModelWarning, match="triangle inequality") as record:
        model = rodyn.Model.from_dh(p)
    assert issubclass(rodyn.ModelWarning, UserWarning)
    assert record[0].filename == __file__  # attributed to the caller's line
    assert model.nv == 1 and any("triangle inequality" in w for w in model.warnings)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(rodyn.ModelWarning, match="triangle inequality"):
            rodyn.load(str(p))
    # a clean model warns nothing
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rodyn.load("ur5")


def test_bad_gravity_and_threads(ur5):
    with pytest.raises(ValueError, match="gravity"):
        ur5.with_gravity([0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="length 3"):
        ur5.with_gravity([0.0, 1.0])
    with pytest.raises(ValueError, match="threads: must be at least 1, got 0"):
        rodyn.set_num_threads(0)
    with pytest.raises(OverflowError):
        rodyn.set_num_threads(-1)
