"""Input conversion (lists, dtypes, strides, F-order), the no-copy read of C-contiguous float64
arrays, and out= handling."""

import numpy as np
import pytest

import rodyn


@pytest.fixture(scope="module")
def state():
    rng = np.random.default_rng(3)
    return tuple(rng.uniform(-1, 1, 6) for _ in range(3))


@pytest.fixture(scope="module")
def batch():
    rng = np.random.default_rng(4)
    return tuple(rng.uniform(-1, 1, (50, 6)) for _ in range(3))


def test_array_likes_are_converted(ur5, state):
    q, qd, qdd = state
    want = rodyn.rnea(ur5, q, qd, qdd)
    assert want.dtype == np.float64 and want.shape == (6,) and want.flags.c_contiguous
    # lists and tuples
    np.testing.assert_array_equal(rodyn.rnea(ur5, list(q), tuple(qd), qdd.tolist()), want)
    # float32 (converted to float64, so the result is that of the rounded values)
    q32, qd32, qdd32 = (x.astype(np.float32) for x in state)
    got = rodyn.rnea(ur5, q32, qd32, qdd32)
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, rodyn.rnea(ur5, *(x.astype(np.float64) for x in (q32, qd32, qdd32))))
    # integers
    np.testing.assert_array_equal(
        rodyn.rnea(ur5, np.zeros(6, dtype=np.int64), [0] * 6, np.ones(6, dtype=np.int32)),
        rodyn.rnea(ur5, np.zeros(6), np.zeros(6), np.ones(6)),
    )
    # a strided view
    wide = np.zeros(12)
    wide[::2] = q
    assert not wide[::2].flags.c_contiguous
    np.testing.assert_array_equal(rodyn.rnea(ur5, wide[::2], qd, qdd), want)
    # non-native byte order
    np.testing.assert_array_equal(rodyn.rnea(ur5, q.astype(">f8"), qd, qdd), want)


def test_fortran_order_and_strided_batches(ur5, batch):
    q, qd, qdd = batch
    want = rodyn.rnea(ur5, q, qd, qdd)
    f = np.asfortranarray(q)
    assert not f.flags.c_contiguous
    np.testing.assert_array_equal(rodyn.rnea(ur5, f, qd, qdd), want)
    wide = np.zeros((50, 12))
    wide[:, 3:9] = qd
    np.testing.assert_array_equal(rodyn.rnea(ur5, q, wide[:, 3:9], qdd), want)
    np.testing.assert_array_equal(rodyn.rnea(ur5, q, qd, qdd.T.copy().T), want)
    # transposed storage of an (n, N) array, the layout Pinocchio's parallel functions take
    np.testing.assert_array_equal(rodyn.rnea(ur5, q.T.copy().T, qd, qdd), want)
    np.testing.assert_array_equal(rodyn.crba(ur5, np.asfortranarray(q)), rodyn.crba(ur5, q))


def test_c_contiguous_float64_is_read_in_place(ur5, batch):
    """A C-contiguous float64 input is read where it is (no copy): an out= overlapping it is
    refused, because rodyn would write into memory it reads. A converted input (a strided view
    of the same memory) is a copy, so the same overlapping out= is accepted and correct."""
    q, qd, qdd = (x.copy() for x in batch)
    with pytest.raises(ValueError, match="share no memory with an input"):
        rodyn.rnea(ur5, q, qd, qdd, out=qdd)
    with pytest.raises(ValueError, match="share no memory with an input"):
        rodyn.rnea(ur5, q[0], qd[0], qdd[0], out=q[0])
    base = np.zeros((50, 12))
    base[:, ::2] = q
    strided = base[:, ::2]  # not contiguous: converted, i.e. copied, before anything is written
    out = base.reshape(-1)[: 50 * 6].reshape(50, 6)  # C-contiguous, overlapping strided's memory
    assert np.shares_memory(strided, out)
    want = rodyn.rnea(ur5, q, qd, qdd)
    got = rodyn.rnea(ur5, strided, qd, qdd, out=out)
    assert got is out
    np.testing.assert_array_equal(out, want)


def test_read_only_inputs_are_accepted(ur5, state):
    q, qd, qdd = (x.copy() for x in state)
    for x in (q, qd, qdd):
        x.flags.writeable = False
    np.testing.assert_array_equal(rodyn.rnea(ur5, q, qd, qdd), rodyn.rnea(ur5, *state))


def test_out_is_filled_and_returned(ur5, state, batch):
    q, qd, qdd = state
    out = np.full(6, np.nan)
    assert rodyn.rnea(ur5, q, qd, qdd, out=out) is out
    np.testing.assert_array_equal(out, rodyn.rnea(ur5, q, qd, qdd))
    m = np.full((6, 6), np.nan)
    assert rodyn.crba(ur5, q, out=m) is m
    np.testing.assert_array_equal(m, rodyn.crba(ur5, q))
    e = np.full((), np.nan)
    assert rodyn.kinetic_energy(ur5, q, qd, out=e) is e
    assert float(e) == rodyn.kinetic_energy(ur5, q, qd)

    bq, bqd, bqdd = batch
    out = np.full((50, 6), np.nan)
    for _ in range(2):  # reused buffer
        assert rodyn.rnea(ur5, bq, bqd, bqdd, out=out) is out
        np.testing.assert_array_equal(out, rodyn.rnea(ur5, bq, bqd, bqdd))
    ms = np.full((50, 6, 6), np.nan)
    assert rodyn.coriolis_matrix(ur5, bq, bqd, out=ms) is ms
    np.testing.assert_array_equal(ms, rodyn.coriolis_matrix(ur5, bq, bqd))
    es = np.full(50, np.nan)
    assert rodyn.potential_energy(ur5, bq, out=es) is es
    np.testing.assert_array_equal(es, rodyn.potential_energy(ur5, bq))
    # a C-contiguous slice of a larger buffer is fine
    big = np.zeros((100, 6))
    rodyn.aba(ur5, bq, bqd, bqdd, out=big[10:60])
    np.testing.assert_array_equal(big[10:60], rodyn.aba(ur5, bq, bqd, bqdd))
    assert not big[:10].any() and not big[60:].any()


@pytest.mark.parametrize(
    "out, message",
    [
        (np.zeros(5), r"out: expected shape \(6,\), got \(5,\)"),
        (np.zeros((1, 6)), r"out: expected shape \(6,\), got \(1, 6\)"),
        (np.zeros(6, dtype=np.float32), "dtype float32"),
        (np.zeros(6, dtype=np.int64), "dtype int64"),
        ([0.0] * 6, "must be a numpy array of dtype float64 and shape \\(6,\\), got a `list`"),
        (np.zeros(12)[::2], "out: must be C-contiguous"),
    ],
)
def test_bad_out_single(ur5, state, out, message):
    with pytest.raises(ValueError, match=message):
        rodyn.rnea(ur5, *state, out=out)


def test_bad_out_batch_and_read_only(ur5, batch):
    q, qd, qdd = batch
    with pytest.raises(ValueError, match=r"out: expected shape \(50, 6\), got \(49, 6\)"):
        rodyn.rnea(ur5, q, qd, qdd, out=np.zeros((49, 6)))
    with pytest.raises(ValueError, match=r"expected shape \(50, 6, 6\), got \(50, 36\)"):
        rodyn.crba(ur5, q, out=np.zeros((50, 36)))
    with pytest.raises(ValueError, match=r"out: expected shape \(50,\), got \(\)"):
        rodyn.kinetic_energy(ur5, q, qd, out=np.zeros(()))
    with pytest.raises(ValueError, match="must be C-contiguous"):
        rodyn.rnea(ur5, q, qd, qdd, out=np.zeros((50, 6), order="F"))
    ro = np.zeros((50, 6))
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="out: cannot be written"):
        rodyn.rnea(ur5, q, qd, qdd, out=ro)
    assert not ro.any()


def test_results_are_new_arrays(ur5, state):
    a = rodyn.rnea(ur5, *state)
    b = rodyn.rnea(ur5, *state)
    assert not np.shares_memory(a, b)
    a[:] = 0  # writeable, and the model's workspace is not affected
    np.testing.assert_array_equal(b, rodyn.rnea(ur5, *state))


def test_single_state_out_overlap_and_read_only(ur5, state):
    q, qd, qdd = state
    buf = np.zeros(20)
    buf[:6] = q
    want = rodyn.rnea(ur5, q, qd, qdd)
    with pytest.raises(ValueError, match="overlaps an input"):
        rodyn.rnea(ur5, buf[:6], qd, qdd, out=buf[5:11])  # one value in common
    assert rodyn.rnea(ur5, buf[:6], qd, qdd, out=buf[6:12]) is not None  # adjacent, disjoint
    np.testing.assert_array_equal(buf[6:12], want)
    np.testing.assert_array_equal(buf[:6], q)  # the input is untouched
    ro = np.zeros(6)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="not writeable"):
        rodyn.rnea(ur5, q, qd, qdd, out=ro)
    assert not ro.any()
    m = np.zeros((6, 6))
    with pytest.raises(ValueError, match="overlaps an input"):
        rodyn.crba(ur5, m[0], out=m)
