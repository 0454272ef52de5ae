"""Frames and kinematics against Pinocchio 4.1's values (frames.csv and frame/*.csv of the Rust
fixtures: world pose, LOCAL_WORLD_ALIGNED Jacobian and its time derivative), batched and state by
state; the local and world conventions from their definitions; finite differences; bad input."""

import numpy as np
import pytest

import rodyn
from conftest import FIXTURES, ROBOTS, TOL, read_csv, rel_err


def fixture_frames(robot):
    return sorted(p.stem for p in (FIXTURES / robot / "frame").glob("*.csv"))


CASES = [(robot, frame) for robot in ROBOTS for frame in fixture_frames(robot)]


@pytest.fixture(scope="module")
def loaded():
    return {robot: rodyn.Model.from_urdf(path) for robot, path in ROBOTS.items()}


def frame_fixture(robot, frame, n):
    """(q, qd, position, rotation, J, Jdot) of the fixture's first 40 states."""
    header, values = read_csv(FIXTURES / robot / "frame" / f"{frame}.csv")
    col = lambda names: values[:, [header.index(c) for c in names]]
    count = values.shape[0]
    sh, states = read_csv(FIXTURES / robot / "states.csv")
    q = states[:count, [sh.index(f"q{i}") for i in range(1, n + 1)]]
    qd = states[:count, [sh.index(f"qd{i}") for i in range(1, n + 1)]]
    grid = lambda p, r, c: [f"{p}{i}_{j}" for i in range(1, r + 1) for j in range(1, c + 1)]
    return (
        q,
        qd,
        col(["x", "y", "z"]),
        col(grid("r", 3, 3)).reshape(-1, 3, 3),
        col(grid("j", 6, n)).reshape(-1, 6, n),
        col(grid("jd", 6, n)).reshape(-1, 6, n),
    )


def test_frames_are_pinocchios(loaded):
    for robot, model in loaded.items():
        with open(FIXTURES / robot / "frames.csv") as f:
            pin = [line.strip().split(",") for line in f.readlines()[1:]]
        frames = rodyn.frames(model)
        assert [f["name"] for f in frames] == [p[0] for p in pin[1:]], robot  # less `universe`
        for k, (f, (name, parent, _)) in enumerate(zip(frames, pin[1:])):
            assert f["parent"] is None if parent == "universe" else model.joint_names[f["parent"]] == parent
            assert f["kind"] in ("body", "joint", "fixed")
            assert f["placement"].shape == (4, 4) and np.allclose(f["placement"][3], [0, 0, 0, 1])
            assert rodyn.frame_id(model, name) == k


@pytest.mark.parametrize("robot,frame", CASES)
def test_pose_jacobian_and_derivative_match_pinocchio(loaded, robot, frame):
    model = loaded[robot]
    q, qd, p, r, j, jd = frame_fixture(robot, frame, model.nv)
    # Batched, by name.
    poses = rodyn.forward_kinematics(model, q, frame)
    assert poses.shape == (len(q), 4, 4)
    assert rel_err(poses[:, :3, 3], p) <= TOL and rel_err(poses[:, :3, :3], r) <= TOL
    assert rel_err(rodyn.frame_jacobian(model, q, frame), j) <= TOL
    assert rel_err(rodyn.frame_jacobian_dot(model, q, qd, frame), jd) <= TOL
    # State by state, by index; every frame at once.
    f = rodyn.frame_id(model, frame)
    for k in (0, len(q) - 1):
        assert rel_err(rodyn.forward_kinematics(model, q[k], f)[:3, 3], p[k]) <= TOL
        assert rel_err(rodyn.frame_jacobian(model, list(q[k]), f), j[k]) <= TOL
        assert rel_err(rodyn.frame_jacobian_dot(model, q[k], qd[k], f), jd[k]) <= TOL
        assert rel_err(rodyn.forward_kinematics(model, q[k])[f][:3, :3], r[k]) <= TOL
    assert rel_err(rodyn.forward_kinematics(model, q)[:, f, :3, 3], p) <= TOL


def test_conventions_follow_from_the_world_aligned_jacobian(ur5):
    rng = np.random.default_rng(3)
    q = rng.uniform(-3, 3, (20, 6))
    wa = rodyn.frame_jacobian(ur5, q, "tool0")
    pose = rodyn.forward_kinematics(ur5, q, "tool0")
    rt = np.transpose(pose[:, :3, :3], (0, 2, 1))
    local = rodyn.frame_jacobian(ur5, q, "tool0", "local")
    assert rel_err(local[:, :3], rt @ wa[:, :3]) < 1e-12 and rel_err(local[:, 3:], rt @ wa[:, 3:]) < 1e-12
    world = rodyn.frame_jacobian(ur5, q, "tool0", convention="world")
    p = pose[:, :3, 3]
    # The world origin's velocity: v + p × ω.
    want = wa[:, :3] + np.cross(p[:, :, None], wa[:, 3:], axis=1)
    assert rel_err(world[:, :3], want) < 1e-12 and rel_err(world[:, 3:], wa[:, 3:]) == 0


def test_jacobian_dot_is_the_derivative_of_the_jacobian(ur5):
    rng = np.random.default_rng(4)
    q, qd = rng.uniform(-3, 3, 6), rng.uniform(-2, 2, 6)
    h = 1e-6
    for c in ("world-aligned", "local", "world"):
        fd = (rodyn.frame_jacobian(ur5, q + h * qd, 5, c) - rodyn.frame_jacobian(ur5, q - h * qd, 5, c)) / (2 * h)
        assert rel_err(rodyn.frame_jacobian_dot(ur5, q, qd, 5, c), fd) < 1e-7, c


@pytest.mark.parametrize("robot,frame", CASES[:6])
def test_frame_velocity_and_acceleration_match_pinocchios_jacobians(loaded, robot, frame):
    """World-aligned: v = J qd and the classical acceleration = Jdot qd + J qdd, with Pinocchio's
    J and Jdot; batched and single."""
    model = loaded[robot]
    q, qd, _, _, j, jd = frame_fixture(robot, frame, model.nv)
    qdd = np.random.default_rng(5).uniform(-2, 2, qd.shape)
    v = rodyn.frame_velocity(model, q, qd, frame)
    a = rodyn.frame_acceleration(model, q, qd, qdd, frame)
    assert v.shape == a.shape == (len(q), 6)
    assert rel_err(v, np.einsum("kij,kj->ki", j, qd)) <= TOL
    assert rel_err(a, np.einsum("kij,kj->ki", jd, qd) + np.einsum("kij,kj->ki", j, qdd)) <= TOL
    assert rel_err(rodyn.frame_velocity(model, q[3], qd[3], frame), v[3]) == 0
    assert rel_err(rodyn.frame_acceleration(model, q[3], qd[3], qdd[3], frame), a[3]) == 0


def test_frame_velocity_and_acceleration_in_every_convention(ur5):
    rng = np.random.default_rng(6)
    q, qd, qdd = (rng.uniform(-2, 2, (10, 6)) for _ in range(3))
    for c in ("world-aligned", "local", "world"):
        j = rodyn.frame_jacobian(ur5, q, "tool0", c)
        assert rel_err(rodyn.frame_velocity(ur5, q, qd, "tool0", c), np.einsum("kij,kj->ki", j, qd)) < 1e-12, c
    # Local: the world-aligned vectors in the frame's axes.
    rt = np.transpose(rodyn.forward_kinematics(ur5, q, "tool0")[:, :3, :3], (0, 2, 1))
    wa = rodyn.frame_acceleration(ur5, q, qd, qdd, "tool0")
    local = rodyn.frame_acceleration(ur5, q, qd, qdd, "tool0", "local")
    assert rel_err(local[:, :3], np.einsum("kij,kj->ki", rt, wa[:, :3])) < 1e-12
    assert rel_err(local[:, 3:], np.einsum("kij,kj->ki", rt, wa[:, 3:])) < 1e-12
    # Second central difference of the frame origin's path q(t) = q + t qd + t²/2 qdd.
    h = 1e-4
    path = lambda t: rodyn.forward_kinematics(ur5, q[0] + t * qd[0] + 0.5 * t * t * qdd[0], "tool0")[:3, 3]
    fd = (path(h) - 2 * path(0.0) + path(-h)) / (h * h)
    assert rel_err(wa[0, :3], fd) < 1e-5
    with pytest.raises(ValueError, match="convention"):
        rodyn.frame_acceleration(ur5, q, qd, qdd, "tool0", "sideways")
    with pytest.raises(ValueError, match="qdd"):
        rodyn.frame_acceleration(ur5, q, qd, qdd[:, :3], "tool0")


def test_empty_batches_and_dh_models():
    model = rodyn.load("two-link")
    assert [f["name"] for f in rodyn.frames(model)] == ["shoulder", "elbow"]
    tip = rodyn.forward_kinematics(model, [0.0, 0.0], "elbow")
    assert np.allclose(tip[:3, 3], [1.7, 0, 0], atol=1e-15)
    assert rodyn.forward_kinematics(model, np.zeros((0, 2))).shape == (0, 2, 4, 4)
    assert rodyn.frame_jacobian(model, np.zeros((0, 2)), 0).shape == (0, 6, 2)


def test_bad_input(ur5):
    q = np.zeros(6)
    with pytest.raises(ValueError, match="no frame 'nope'.*'tool0'"):
        rodyn.frame_jacobian(ur5, q, "nope")
    with pytest.raises(ValueError, match="no frame"):
        rodyn.frame_id(ur5, "")
    with pytest.raises(ValueError, match="index 99 is out of range"):
        rodyn.forward_kinematics(ur5, q, 99)
    with pytest.raises(ValueError, match="convention"):
        rodyn.frame_jacobian(ur5, q, "tool0", "LOCAL")
    with pytest.raises(ValueError, match=r"expected shape \(6,\)"):
        rodyn.frame_jacobian(ur5, np.zeros(5), "tool0")
    with pytest.raises(ValueError, match="not finite"):
        rodyn.forward_kinematics(ur5, [0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="does not match"):
        rodyn.frame_jacobian_dot(ur5, np.zeros((3, 6)), np.zeros((2, 6)), "tool0")
    with pytest.raises(TypeError):
        rodyn.frame_jacobian(ur5, q, 1.5)
