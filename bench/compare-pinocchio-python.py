#!/usr/bin/env python3
"""rodyn's Python package against Pinocchio's Python bindings, on the same states, in one process.

Usage (normally through bench/compare-pinocchio-python.sh, which builds the release wheel and
runs this with the Pinocchio venv of ../shared/anchors):

    compare-pinocchio-python.py [--states 1000] [--batch 100000] [--rounds 5] [--threads 1,2]

1. Per call, UR5 and Panda: rnea, aba, crba on `--states` random states, each a Python `for`
   loop over pre-built float64 arrays calling `rodyn.rnea(model, q, qd, qdd)` /
   `pin.rnea(model, data, q, v, a)` (so the time includes the binding overhead and the loop);
   thread CPU time per call; rodyn also with `out=` (a reused result buffer). Pinocchio's aba
   and crba are timed in both of its conventions
   (LOCAL, WORLD) and the faster one is kept.
2. Batch, UR5, `--batch` states: `rodyn.rnea(model, Q, Qd, Qdd, out=T)` ((N, n) arrays, after
   `rodyn.set_num_threads(t)`) against `pin.rneaInParallel(t, pin.ModelPool(model, t), q, v, a,
   tau)` ((nq, N) arrays, column-major so every state is contiguous, as Eigen wants them), and
   the same for aba; wall time, states per second; plus a Python loop over `pin.rnea`.

Every measurement is interleaved (rodyn, Pinocchio, rodyn, ... in each round) and the best of
`--rounds` rounds is reported; results of both libraries are checked to agree (1e-9 relative)
before timing. Prints markdown tables.
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

import rodyn

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = {"UR5": ("ur5", "ur5_robot.urdf"), "Panda": ("panda", "panda.urdf")}


def rel_err(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)) / (1.0 + np.abs(np.asarray(b)))))


def states(model_pin, n, count, seed):
    rng = np.random.default_rng(seed)
    lo = np.maximum(model_pin.lowerPositionLimit, -np.pi)
    hi = np.minimum(model_pin.upperPositionLimit, np.pi)
    q = rng.uniform(lo, hi, size=(count, n))
    qd, qdd, tau = (rng.uniform(-2, 2, size=(count, n)) for _ in range(3))
    return q, qd, qdd, tau


def best_interleaved(fns, rounds, clock):
    """Best time of each function over `rounds` rounds, the functions alternating in each round."""
    best = [float("inf")] * len(fns)
    for f in fns:  # warm-up
        f()
    for _ in range(rounds):
        for i, f in enumerate(fns):
            t0 = clock()
            f()
            best[i] = min(best[i], clock() - t0)
    return best


def per_call(args):
    rows = []
    for label, (bundled, urdf) in ROBOTS.items():
        mr = rodyn.load(bundled)
        mp = pin.buildModelFromUrdf(str(ROOT / "models" / "urdf" / urdf))
        dp = mp.createData()
        n = mr.nv
        assert mp.nq == mp.nv == n, "these robots have one q per joint"
        assert list(mp.names)[1:] == mr.joint_names, "same joint order"
        Q, V, A, T = states(mp, n, args.states, seed=1)
        S = [tuple(np.ascontiguousarray(x[k]) for x in (Q, V, A, T)) for k in range(args.states)]
        L, W = pin.Convention.LOCAL, pin.Convention.WORLD
        # agreement first
        for q, v, a, t in S[:50]:
            assert rel_err(rodyn.rnea(mr, q, v, a), pin.rnea(mp, dp, q, v, a)) < 1e-9
            assert rel_err(rodyn.aba(mr, q, v, t), pin.aba(mp, dp, q, v, t, L)) < 1e-9
            assert rel_err(rodyn.crba(mr, q), pin.crba(mp, dp, q, L)) < 1e-9

        # Plain loops (no lambda in between), the same shape for both libraries.
        def r_rnea():
            for q, v, a, t in S:
                rodyn.rnea(mr, q, v, a)

        o_vec, o_mat = np.zeros(n), np.zeros((n, n))

        def r_rnea_out():
            for q, v, a, t in S:
                rodyn.rnea(mr, q, v, a, out=o_vec)

        def r_aba_out():
            for q, v, a, t in S:
                rodyn.aba(mr, q, v, t, out=o_vec)

        def r_crba_out():
            for q, v, a, t in S:
                rodyn.crba(mr, q, out=o_mat)

        def p_rnea():
            for q, v, a, t in S:
                pin.rnea(mp, dp, q, v, a)

        def r_aba():
            for q, v, a, t in S:
                rodyn.aba(mr, q, v, t)

        def p_aba_local():
            for q, v, a, t in S:
                pin.aba(mp, dp, q, v, t, L)

        def p_aba_world():
            for q, v, a, t in S:
                pin.aba(mp, dp, q, v, t, W)

        def r_crba():
            for q, v, a, t in S:
                rodyn.crba(mr, q)

        def p_crba_local():
            for q, v, a, t in S:
                pin.crba(mp, dp, q, L)

        def p_crba_world():
            for q, v, a, t in S:
                pin.crba(mp, dp, q, W)

        def empty_loop():
            for q, v, a, t in S:
                pass

        cases = {
            "rnea": (r_rnea, r_rnea_out, [p_rnea]),
            "aba": (r_aba, r_aba_out, [p_aba_local, p_aba_world]),
            "crba": (r_crba, r_crba_out, [p_crba_local, p_crba_world]),
        }
        empty = best_interleaved([empty_loop], args.rounds, time.thread_time_ns)[0]
        for algo, (ours, ours_out, theirs) in cases.items():
            times = best_interleaved([ours, ours_out, *theirs], args.rounds, time.thread_time_ns)
            r_ns, o_ns, p_ns = times[0] / args.states, times[1] / args.states, min(times[2:]) / args.states
            rows.append((label, algo, r_ns, o_ns, p_ns, empty / args.states))
    print(f"\n### Per call ({args.states} states, best of {args.rounds} interleaved rounds, thread CPU time)\n")
    print("| robot | algorithm | rodyn (Python) | Pinocchio (Python) | rodyn / Pinocchio | rodyn, `out=` | ratio with `out=` |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for label, algo, r, o, p, _ in rows:
        print(f"| {label} | {algo} | {r:.0f} ns | {p:.0f} ns | {r / p:.2f} | {o:.0f} ns | {o / p:.2f} |")
    print(f"\n(The bare Python loop over the states costs {rows[0][5]:.0f} ns per state, included in all.)")
    return rows


def batch(args):
    mr = rodyn.load("ur5")
    mp = pin.buildModelFromUrdf(str(ROOT / "models" / "urdf" / "ur5_robot.urdf"))
    N, n = args.batch, mr.nv
    Q, V, A, T = states(mp, n, N, seed=2)
    # Pinocchio's layout: (nq, N), column-major (each state contiguous) = the transpose of (N, n) C-order.
    Qp, Vp, Ap, Tp = (x.T for x in (Q, V, A, T))
    assert Qp.flags.f_contiguous
    out_r = np.zeros((N, n))
    out_p = np.zeros((N, n)).T
    rows = []
    rust = {}

    def rust_round():
        r = subprocess.run(
            [args.rodyn_cli, "bench", "ur5", "--only", "rnea", "--throughput", "1000000", "--json"],
            check=True,
            capture_output=True,
            text=True,
        )
        for threads, x in json.loads(r.stdout)["throughput"]["states_per_s"].items():
            rust[int(threads)] = max(rust.get(int(threads), 0.0), x)

    default_threads = rodyn.get_num_threads()
    for t in args.threads:
        pool = pin.ModelPool(mp, t)
        rodyn.set_num_threads(t)
        # agreement first
        pin.rneaInParallel(t, pool, Qp, Vp, Ap, out_p)
        assert rel_err(rodyn.rnea(mr, Q, V, A, out=out_r), out_p.T) < 1e-9
        pin.abaInParallel(t, pool, Qp, Vp, Tp, out_p)
        assert rel_err(rodyn.aba(mr, Q, V, T, out=out_r), out_p.T) < 1e-9
        for algo, ours, theirs in (
            (
                "rnea",
                lambda: rodyn.rnea(mr, Q, V, A, out=out_r),
                lambda: pin.rneaInParallel(t, pool, Qp, Vp, Ap, out_p),
            ),
            (
                "aba",
                lambda: rodyn.aba(mr, Q, V, T, out=out_r),
                lambda: pin.abaInParallel(t, pool, Qp, Vp, Tp, out_p),
            ),
        ):
            fns = [ours, theirs]
            if args.rodyn_cli and algo == "rnea" and t == args.threads[0]:
                fns.append(rust_round)  # rodyn's Rust throughput, alternating with these rounds
            r, p = best_interleaved(fns, args.rounds, time.perf_counter)[:2]
            rows.append((algo, t, N / r, N / p))
    rodyn.set_num_threads(None)
    assert rodyn.get_num_threads() == default_threads
    # a Python loop over pin.rnea, for scale (on the first 20,000 states)
    dp = mp.createData()
    k = min(N, 20000)
    S = [(Q[i].copy(), V[i].copy(), A[i].copy()) for i in range(k)]

    def p_loop():
        for q, v, a in S:
            pin.rnea(mp, dp, q, v, a)

    (loop_s,) = best_interleaved([p_loop], args.rounds, time.perf_counter)
    print(f"\n### Batch of {N:,} UR5 states (best of {args.rounds} interleaved rounds, wall time, M states/s)\n")
    print("| algorithm | threads | rodyn (Python, one call) | Pinocchio `*InParallel` | rodyn / Pinocchio |")
    print("|---|---:|---:|---:|---:|")
    for algo, t, r, p in rows:
        print(f"| {algo} | {t} | {r / 1e6:.2f} M/s | {p / 1e6:.2f} M/s | {r / p:.2f}× |")
    if rust:
        print("\nrodyn's in-memory Rust RNEA throughput in the same run (`rodyn bench ur5 --only rnea --throughput")
        print("1000000`, best of the rounds, run alternating with the 1-thread rnea rounds; 1000 states in cache, nothing written) and the Python batch's share of it:\n")
        print("| threads | Rust in memory | Python batch rnea | Python / Rust |")
        print("|---:|---:|---:|---:|")
        for algo, t, r, p in rows:
            if algo == "rnea" and t in rust:
                print(f"| {t} | {rust[t] / 1e6:.2f} M/s | {r / 1e6:.2f} M/s | {100 * r / rust[t]:.0f} % |")
    print(f"\n(A Python loop over `pin.rnea`: {k / loop_s / 1e6:.2f} M states/s.)")
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--states", type=int, default=1000)
    p.add_argument("--batch", type=int, default=100_000)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--threads", default="1,2", type=lambda s: [int(x) for x in s.split(",")])
    p.add_argument(
        "--rodyn-cli",
        help="the release `rodyn` binary: also run `rodyn bench ur5 --only rnea --throughput 1000000 --json` "
        "once per round, to compare the batch with rodyn's in-memory Rust throughput measured in the same run",
    )
    a = p.parse_args()
    if a.rounds < 3:
        p.error("--rounds must be at least 3")
    print(
        f"rodyn {rodyn.__version__} ({Path(rodyn.__file__).parent}), pin {pin.__version__}, numpy {np.__version__}, "
        f"python {sys.version.split()[0]}, {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}, "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}"
    )
    per_call(a)
    batch(a)


if __name__ == "__main__":
    main()
