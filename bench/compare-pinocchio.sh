#!/usr/bin/env bash
# compare-pinocchio.sh — rodyn against Pinocchio 4.1 (C++), per call, on the same states,
# interleaved in time, per robot and algorithm (rnea, crba, aba, gravity, nle, coriolis, minv,
# rnea_derivatives, aba_derivatives, kinematics, jacobian, regressor: every one that this rodyn
# build's `rodyn bench --json` reports; the others show "-").
#
#   bench/compare-pinocchio.sh [ROBOT ...]
#
# ROBOT          a robot of models/urdf/ (ur5, panda, kinova, finger-edu, double-pendulum, and
#                dual-panda: two Pandas on a torso, 19 DOF, a branched tree) or a path to a .urdf
#                file; default: those six.
# For each robot: 1000 random states (`oracle.sh random-states --n 1000 --seed 1`, into a work
# folder, not the repository); rodyn is built once (`cargo build --release -p rodyn-cli`); then
# RUNS rounds, each timing every robot with `../shared/anchors/bench.sh --states F URDF`
# (Pinocchio, native and wheel builds) and `rodyn bench URDF --states F --json` back to back
# (the order of the two flips every round). Both report the median ns per call of thread CPU
# time over REPS repetitions of >= MIN_REP_MS ms each, over all 1000 states.
#
# Prints a markdown report on stdout (date, command, machine, load, then the table: robot, nv,
# algorithm, Pinocchio's variant, rodyn ns and Pinocchio native ns (medians over the rounds),
# rodyn / Pinocchio (the median of the per-round ratios) and the min-max of the per-round
# ratios; the wheel build's median is shown for information). Where Pinocchio has a LOCAL and a
# WORLD variant (crba, aba) the faster one (lower median over the rounds, per robot) is the
# reference and is named in the table. Mapping of rodyn's keys to bench.sh's: kinematics = fk
# (all placements), jacobian = frame_jac (one frame's, from q), rnea_derivatives = rnea_derivs,
# aba_derivatives = aba_derivs; the others have the same name. Before timing, rodyn's results are checked against
# `oracle.sh` on the same states (rnea, crba, aba, gravity, coriolis): a disagreement beyond
# 1e-9 relative is flagged in the table and makes the exit status 3. Progress goes to stderr.
#
# Env: RUNS (3), REPS (10), MIN_REP_MS (50), WORK_DIR (default: a fresh temporary folder,
#      removed at the end unless KEEP=1), ANCHORS (default <repo>/../shared/anchors),
#      ANCHORS_WORK (Pinocchio's work folder, default $HOME/.cache/rodyn-anchors),
#      CARGO_TARGET_DIR (where cargo puts the rodyn binary).
# Needs Pinocchio set up first (`../shared/anchors/setup.sh`, once) and python3 (stdlib only).
set -euo pipefail

die() { echo "compare-pinocchio: error: $*" >&2; exit 1; }
say() { echo "compare-pinocchio: $*" >&2; }

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/.." && pwd)"
ANCHORS="${ANCHORS:-$REPO/../shared/anchors}"
ANCHORS_WORK="${ANCHORS_WORK:-$HOME/.cache/rodyn-anchors}"
RUNS="${RUNS:-3}"
REPS="${REPS:-10}"
MIN_REP_MS="${MIN_REP_MS:-50}"
# rodyn's keys in the order of the table (those this build lacks show "-").
ALGOS="rnea,crba,aba,gravity,nle,coriolis,minv,rnea_derivatives,aba_derivatives,kinematics,jacobian,regressor"

case "${1:-}" in
  -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
esac
for v in RUNS REPS MIN_REP_MS; do
  case "${!v}" in ''|*[!0-9]*|0) die "$v=${!v}: expected a positive integer" ;; esac
done
command -v python3 >/dev/null || die "python3 not found (needed to parse the outputs)"

# Pinocchio must be set up: the anchors folder, its venv and both C++ benchmarks.
[ -x "$ANCHORS/bench.sh" ] && [ -x "$ANCHORS/oracle.sh" ] \
  || die "no Pinocchio anchors at $ANCHORS (expected bench.sh and oracle.sh there; set ANCHORS=...)"
ANCHORS="$(cd "$ANCHORS" && pwd)"
missing=()
for f in venv/bin/python build/bench_pin_native build/bench_pin_wheel; do
  [ -x "$ANCHORS_WORK/$f" ] || missing+=("$ANCHORS_WORK/$f")
done
if [ ${#missing[@]} -gt 0 ]; then
  die "Pinocchio is not set up (missing ${missing[*]}): run $ANCHORS/setup.sh first (needs PyPI and g++, takes 3-6 min), or set ANCHORS_WORK to its work folder"
fi
export ANCHORS_WORK

# The robots: name used by rodyn's tables, URDF path (models/urdf/NAME.urdf; dual_panda is not
# bundled in the binary but lives there too, made by scripts/make-dual-panda.py).
declare -A BUNDLED=(
  [ur5]=ur5_robot [panda]=panda [kinova]=kinova [finger-edu]=finger_edu
  [double-pendulum]=double_pendulum_continuous [dual-panda]=dual_panda
)
ARGS_GIVEN="$*"
[ $# -gt 0 ] || set -- ur5 panda kinova finger-edu double-pendulum dual-panda
URDFS=() NAMES=()
for r in "$@"; do
  if [ -n "${BUNDLED[$r]:-}" ]; then
    u="$REPO/models/urdf/${BUNDLED[$r]}.urdf"
  else
    u="$r"
  fi
  [ -f "$u" ] || die "$r: not a bundled robot (${!BUNDLED[*]}) nor a .urdf file"
  case "$u" in *.urdf) ;; *) die "$u: expected a .urdf file" ;; esac
  u="$(cd "$(dirname "$u")" && pwd)/$(basename "$u")"
  URDFS+=("$u")
  NAMES+=("$(basename "${u%.urdf}")")
done

if [ -n "${WORK_DIR:-}" ]; then
  W="$WORK_DIR"
  mkdir -p "$W"
else
  W="$(mktemp -d "${TMPDIR:-/tmp}/rodyn-compare.XXXXXX")"
  [ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$W"' EXIT
fi
say "work folder $W"

LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
DATE="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
T0=$SECONDS

say "building rodyn (cargo build --release -p rodyn-cli)"
(cd "$REPO" && cargo build --release -p rodyn-cli --quiet) || die "cargo build failed"
TARGET="${CARGO_TARGET_DIR:-$REPO/target}"
case "$TARGET" in /*) ;; *) TARGET="$REPO/$TARGET" ;; esac
RODYN="$TARGET/release/rodyn"
[ -x "$RODYN" ] || die "$RODYN: not built"
# The algorithms of ALGOS this build can time: `rodyn bench --help` lists the values of --only
# ("- rnea: ..."); a key written with "_" may be spelled with "-" there.
VALUES="$("$RODYN" bench --help | sed -n 's/^ *- \([a-z0-9_-]*\):.*/\1/p')"
ONLY="" HAVE=""
for a in ${ALGOS//,/ }; do
  for v in "$a" "${a//_/-}"; do
    if printf '%s\n' "$VALUES" | grep -qx -- "$v"; then
      ONLY="${ONLY:+$ONLY,}$v" HAVE="${HAVE:+$HAVE,}$a"
      break
    fi
  done
done
[ -n "$ONLY" ] || die "rodyn bench --help lists none of $ALGOS"
say "rodyn times: $HAVE (not yet in this build: $(comm -23 <(tr , '\n' <<< "$ALGOS" | sort) <(tr , '\n' <<< "$HAVE" | sort) | paste -sd, - || true))"

for k in "${!URDFS[@]}"; do
  st="$W/${NAMES[$k]}.states.csv"
  if [ ! -s "$st" ]; then
    say "states for ${NAMES[$k]}: oracle.sh random-states --n 1000 --seed 1"
    "$ANCHORS/oracle.sh" random-states --urdf "${URDFS[$k]}" --n 1000 --seed 1 --out "$st.tmp"
    mv -f "$st.tmp" "$st"
  fi
done

# Correctness first: a timing of a wrong result means nothing. rodyn's batch commands against the
# oracle on the same states (nle has no oracle subcommand: it is covered by rnea's code path).
say "checking rodyn against the Pinocchio oracle on the same states"
mkdir -p "$W/check"
CHECKS=("rnea:inverse" "crba:mass-matrix" "aba:forward" "gravity:gravity" "coriolis:coriolis")
for k in "${!URDFS[@]}"; do
  name=${NAMES[$k]} st="$W/${NAMES[$k]}.states.csv"
  for c in "${CHECKS[@]}"; do
    algo=${c%%:*} cmd=${c#*:}
    "$ANCHORS/oracle.sh" "$algo" --urdf "${URDFS[$k]}" --in "$st" --out "$W/check/$name.$algo.pin.csv" \
      || die "oracle.sh $algo failed on $name"
    "$RODYN" "$cmd" "${URDFS[$k]}" --states "$st" --output "$W/check/$name.$algo.rodyn.csv" \
      || die "rodyn $cmd failed on $name"
  done
done
python3 - "$W/check" "${NAMES[@]}" > "$W/check.json" <<'EOF'
import csv, json, sys
d, names = sys.argv[1], sys.argv[2:]
out = {}
for name in names:
    for algo in ("rnea", "crba", "aba", "gravity", "coriolis"):
        with open(f"{d}/{name}.{algo}.pin.csv") as f:
            p = list(csv.reader(f))
        with open(f"{d}/{name}.{algo}.rodyn.csv") as f:
            r = list(csv.reader(f))
        if algo == "gravity":  # the oracle names gravity torques tau1..taun, rodyn g1..gn
            r[0] = ["tau" + c[1:] if c.startswith("g") else c for c in r[0]]
        if p[0] != r[0] or len(p) != len(r):
            out[f"{name}/{algo}"] = f"columns or rows differ: {p[0][:3]} x {len(p)} vs {r[0][:3]} x {len(r)}"
            continue
        err = max((abs(float(x) - float(y)) / (1 + abs(float(x)))
                   for a, b in zip(p[1:], r[1:]) for x, y in zip(a, b)), default=0.0)
        out[f"{name}/{algo}"] = err
json.dump(out, sys.stdout)
EOF
BAD="$(python3 -c 'import json,sys; print(" ".join(k for k, v in json.load(open(sys.argv[1])).items() if not (isinstance(v, float) and v <= 1e-9)))' "$W/check.json")"
[ -z "$BAD" ] || say "WARNING: rodyn disagrees with Pinocchio (max rel. error > 1e-9) on: $BAD (their timings are flagged in the table)"

run_pinocchio() { # k round
  local k=$1 r=$2 name=${NAMES[$1]} out raw
  out="$W/pin.$name.r$r.txt"
  REPS=$REPS MIN_REP_MS=$MIN_REP_MS RUNS=1 \
    "$ANCHORS/bench.sh" --states "$W/$name.states.csv" "${URDFS[$k]}" > "$out" 2> "$out.err" \
    || { cat "$out.err" >&2; die "bench.sh failed on $name"; }
  # The raw outputs of this very run (bench.sh prints their folder; results/latest may already
  # be another caller's run).
  raw="$(sed -n 's/^raw outputs[^:]*: //p' "$out" | tail -1)"
  [ -n "$raw" ] && [ -d "$raw" ] || die "bench.sh on $name: no raw output folder in its output ($out)"
  mkdir -p "$W/pin-raw/$name.r$r"
  cp "$raw"/* "$W/pin-raw/$name.r$r/"
}

run_rodyn() { # k round
  local k=$1 r=$2 name=${NAMES[$1]}
  "$RODYN" bench "${URDFS[$k]}" --states "$W/$name.states.csv" --json --reps "$REPS" \
    --min-rep-ms "$MIN_REP_MS" ${ONLY:+--only "$ONLY"} > "$W/rodyn.$name.r$r.json" \
    || die "rodyn bench failed on $name"
}

for r in $(seq 1 "$RUNS"); do
  for k in "${!URDFS[@]}"; do
    say "round $r/$RUNS: ${NAMES[$k]} (load $(cut -d' ' -f1 /proc/loadavg))"
    if [ $((r % 2)) = 1 ]; then
      run_pinocchio "$k" "$r"; run_rodyn "$k" "$r"
    else
      run_rodyn "$k" "$r"; run_pinocchio "$k" "$r"
    fi
  done
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
ELAPSED=$((SECONDS - T0))

CPU="$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)"
PROBES="$(grep -h '^# cpu probe' "$W"/pin-raw/*/*.native.run1.txt 2>/dev/null | sed 's/.* at \([0-9.]*\) .*/\1/' | sort -n | sed -n '1p;$p' | paste -sd- -)"
COMMIT="$(cd "$REPO" && git rev-parse --short HEAD 2>/dev/null || echo '?')"
DIRTY="$(cd "$REPO" && git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo ' (with uncommitted changes)' || true)"

export META_DATE="$DATE" META_COMMIT="$COMMIT$DIRTY" META_ARGS="$ARGS_GIVEN" META_RUNS="$RUNS" \
  META_REPS="$REPS" META_MIN_REP_MS="$MIN_REP_MS" META_CPU="$CPU" META_NPROC="$(nproc)" \
  META_LOAD_BEFORE="$LOAD_BEFORE" META_LOAD_AFTER="$LOAD_AFTER" META_PROBES="$PROBES" META_ELAPSED="$ELAPSED"
python3 - "$W" "$RUNS" "$ALGOS" "${NAMES[@]}" <<'EOF'
import glob, json, os, statistics, sys

W, runs, algos, names = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(","), sys.argv[4:]
# rodyn key -> bench.sh's raw keys (two: Pinocchio's LOCAL and WORLD variants; the faster is used).
PIN_KEYS = {"crba": ["crba_local", "crba_world"], "aba": ["aba_local", "aba_world"],
            "kinematics": ["fk"], "jacobian": ["frame_jac"], "rnea_derivatives": ["rnea_derivs"],
            "aba_derivatives": ["aba_derivs"]}
VARIANT = {"crba_local": "LOCAL", "crba_world": "WORLD", "aba_local": "LOCAL", "aba_world": "WORLD"}

def parse_pin(path):
    """bench_pin.cpp's raw output: '# model=... nv=N ...', then 'algo median_ns min_ns max_ns wall_med' rows."""
    vals, nv = {}, None
    with open(path) as f:
        for line in f:
            if line.startswith("# model"):
                for tok in line[1:].split():
                    if tok.startswith("nv="):
                        nv = int(tok[3:])
            elif line.strip() and not line.startswith("#") and not line.startswith("algo"):
                parts = line.split()
                if len(parts) == 5:
                    vals[parts[0]] = float(parts[1])
    return vals, nv

def one(pattern):
    files = glob.glob(pattern)
    if len(files) != 1:
        sys.exit(f"compare-pinocchio: error: expected one file matching {pattern}, found {len(files)}")
    return files[0]

check = json.load(open(os.path.join(W, "check.json")))
bad = []

def check_cell(name, a):
    v = check.get(f"{name}/{a}")
    if v is None:
        return "- (no oracle)" if a == "nle" else "- (not checked)"
    if isinstance(v, float) and v <= 1e-9:
        return f"{v:.0e}"
    bad.append(f"{name}/{a}")
    return f"**MISMATCH** ({v:.1e})" if isinstance(v, float) else f"**MISMATCH** ({v})"

med = statistics.median
rows = []
for name in names:
    nvs = set()
    rodyn = {a: [] for a in algos}
    native, wheel = [], []
    for r in range(1, runs + 1):
        rj = json.load(open(os.path.join(W, f"rodyn.{name}.r{r}.json")))
        nvs.add(("rodyn", rj["dof"]))
        nat, nv = parse_pin(one(os.path.join(W, "pin-raw", f"{name}.r{r}", f"*.{name}.native.run1.txt")))
        whl, _ = parse_pin(one(os.path.join(W, "pin-raw", f"{name}.r{r}", f"*.{name}.wheel.run1.txt")))
        nvs.add(("pinocchio", nv))
        native.append(nat)
        wheel.append(whl)
        for a in algos:
            if a in rj:
                rodyn[a].append(rj[a]["median_ns"])
    if len({v for _, v in nvs}) != 1:
        sys.exit(f"compare-pinocchio: error: {name}: the two disagree on the number of DOF: {sorted(nvs)}")
    nv = nvs.pop()[1]
    for i, a in enumerate(algos):
        keys = [k for k in PIN_KEYS.get(a, [a]) if all(k in nat for nat in native)]
        if not keys:
            sys.exit(f"compare-pinocchio: error: {name}: bench.sh reported no {'/'.join(PIN_KEYS.get(a, [a]))}")
        key = min(keys, key=lambda k: med([nat[k] for nat in native]))
        pin = [nat[key] for nat in native]
        variant = VARIANT.get(key, "")
        cells = [name if i == 0 else "", str(nv) if i == 0 else "", a, variant]
        if len(rodyn[a]) == runs:
            ratio = [ro / pn for ro, pn in zip(rodyn[a], pin)]
            cells += [f"{med(rodyn[a]):.0f}", f"{med(pin):.0f}",
                      f"{med([w.get(key, float('nan')) for w in wheel]):.0f}",
                      f"**{med(ratio):.2f}**", f"{min(ratio):.2f}–{max(ratio):.2f}",
                      " ".join(f"{x:.2f}" for x in ratio), check_cell(name, a)]
        else:  # not in this rodyn build
            cells += ["-", f"{med(pin):.0f}", f"{med([w.get(key, float('nan')) for w in wheel]):.0f}",
                      "-", "-", "-", "-"]
        rows.append(cells)

m = {k[5:].lower(): v for k, v in os.environ.items() if k.startswith("META_")}
cmd = "bench/compare-pinocchio.sh" + (" " + m["args"] if m["args"] else "")
print(f"""# rodyn vs Pinocchio 4.1 (C++), ns per call

* date: {m['date']}, rodyn commit {m['commit']}
* command: `RUNS={m['runs']} REPS={m['reps']} MIN_REP_MS={m['min_rep_ms']} {cmd}`
* machine: {m['cpu']}, {m['nproc']} CPUs; load average (1, 5, 15 min) before: {m['load_before']}, after: {m['load_after']};
  Pinocchio's CPU probe {m['probes']} GHz-equivalent; {m['elapsed']} s in all
* method: per robot, 1000 states (`oracle.sh random-states --n 1000 --seed 1`), the same file for both;
  {runs} rounds, each running `../shared/anchors/bench.sh --states F URDF` and `rodyn bench URDF --states F --json`
  back to back (order flipped every round); each tool reports the median over {m['reps']} repetitions
  (each >= {m['min_rep_ms']} ms of thread CPU time) of ns per call over all states.
* columns: rodyn and Pinocchio (native: header-only, -O3 -march=native) are medians over the rounds; the ratio is
  rodyn / Pinocchio native per round: median and min–max over the rounds (< 1: rodyn faster); for crba and aba the
  reference is the faster (per robot, over the rounds) of Pinocchio's Convention::LOCAL and WORLD, named in the
  "Pinocchio variant" column; rodyn's kinematics is bench.sh's fk (all placements), jacobian its frame_jac (one
  frame's, from q), rnea/aba_derivatives its rnea/aba_derivs; "-": not in this rodyn build (Pinocchio's time is
  still shown); "wheel" is Pinocchio's precompiled library, for information; the last column is
  the largest |rodyn − Pinocchio| / (1 + |Pinocchio|) over all states and outputs of rodyn's batch command
  (`inverse`, `mass-matrix`, `forward`, `gravity`, `coriolis`) against `oracle.sh` (checked once, before timing).
""")
head = ["robot", "nv", "algorithm", "Pinocchio variant", "rodyn ns", "Pinocchio ns (native)", "Pinocchio ns (wheel)",
        "rodyn / Pinocchio", "ratio min–max", "per round", "max rel. err vs oracle"]
print("| " + " | ".join(head) + " |")
print("|---|---:|---|---|---:|---:|---:|---:|---:|---|---:|")
for r in rows:
    print("| " + " | ".join(r) + " |")
if bad:
    print(f"\n**WARNING**: rodyn's results disagree with Pinocchio's oracle on {', '.join(bad)}: those timings are of wrong code.")
    sys.exit(3)
EOF
