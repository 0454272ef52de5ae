#!/usr/bin/env bash
# throughput.sh — batch throughput of `rodyn inverse` (RNEA over a CSV of states) with 1 and 2
# rayon threads, and how much of its wall time RNEA itself takes.
#
#   bench/throughput.sh
#
# Makes a states CSV of ROWS (1,000,000) rows for ur5 (columns q1..q6, qd1..qd6, qdd1..qdd6;
# q in [−π, π], q̇, q̈ in [−2, 2], seed 1, shortest round-trip decimals) in a temporary folder,
# builds rodyn once (`cargo build --release -p rodyn-cli`), then for RUNS (3) rounds runs
#   RAYON_NUM_THREADS=1 rodyn inverse ur5 --states F --output OUT
#   RAYON_NUM_THREADS=2 rodyn inverse ur5 --states F --output OUT
# alternating (the order flips every round), and prints a markdown report: states/s per round
# and thread count, the median, the speed-up (per-round ratio, median and min-max), and a
# breakdown of the one-thread wall time: RNEA alone (`rodyn bench ur5 --only rnea` median ns per
# call × ROWS) against the rest (CSV parsing, number formatting and writing), and the in-memory
# throughput of the same number of RNEA calls on 1 thread and on every core
# (`rodyn bench ur5 --only rnea --throughput ROWS`).
#
# Env: ROWS (1000000), RUNS (3), WORK_DIR (default: a fresh temporary folder, removed at the
#      end unless KEEP=1), CARGO_TARGET_DIR.
set -euo pipefail

die() { echo "throughput: error: $*" >&2; exit 1; }
say() { echo "throughput: $*" >&2; }

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/.." && pwd)"
ROWS="${ROWS:-1000000}"
RUNS="${RUNS:-3}"
case "${1:-}" in
  -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
  "") ;;
  *) die "no arguments expected (see --help)" ;;
esac
for v in ROWS RUNS; do
  case "${!v}" in ''|*[!0-9]*|0) die "$v=${!v}: expected a positive integer" ;; esac
done
command -v python3 >/dev/null || die "python3 not found (needed to write the states)"

if [ -n "${WORK_DIR:-}" ]; then
  W="$WORK_DIR"
  mkdir -p "$W"
else
  W="$(mktemp -d "${TMPDIR:-/tmp}/rodyn-throughput.XXXXXX")"
  [ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$W"' EXIT
fi
say "work folder $W"
DATE="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"

say "building rodyn (cargo build --release -p rodyn-cli)"
(cd "$REPO" && cargo build --release -p rodyn-cli --quiet) || die "cargo build failed"
TARGET="${CARGO_TARGET_DIR:-$REPO/target}"
case "$TARGET" in /*) ;; *) TARGET="$REPO/$TARGET" ;; esac
RODYN="$TARGET/release/rodyn"
[ -x "$RODYN" ] || die "$RODYN: not built"

F="$W/ur5.states.$ROWS.csv"
if [ ! -s "$F" ]; then
  say "writing $ROWS states to $F"
  python3 - "$F" "$ROWS" <<'EOF'
import math, random, sys
path, rows = sys.argv[1], int(sys.argv[2])
n = 6
rng = random.Random(1)
u = rng.uniform
with open(path + ".tmp", "w") as f:
    f.write(",".join(f"{p}{i}" for p in ("q", "qd", "qdd") for i in range(1, n + 1)) + "\n")
    pi = math.pi
    out = []
    for k in range(rows):
        vals = [u(-pi, pi) for _ in range(n)] + [u(-2.0, 2.0) for _ in range(2 * n)]
        out.append(",".join(map(repr, vals)))
        if len(out) == 10000:
            f.write("\n".join(out) + "\n")
            out = []
    if out:
        f.write("\n".join(out) + "\n")
import os
os.replace(path + ".tmp", path)
EOF
fi
SIZE_MB="$(du -m "$F" | cut -f1)"

# One run: prints "wall user sys" (s) of `rodyn inverse` with $1 threads; checks the output.
run_inverse() {
  local threads=$1 out="$W/out.$1.csv" t
  rm -f "$out"
  TIMEFORMAT='%R %U %S'
  t="$( { time RAYON_NUM_THREADS=$threads "$RODYN" inverse ur5 --states "$F" --output "$out" >/dev/null 2>"$W/err.txt"; } 2>&1 )" \
    || { cat "$W/err.txt" >&2; die "rodyn inverse failed ($threads threads)"; }
  local lines
  lines="$(wc -l < "$out")"
  [ "$lines" = $((ROWS + 1)) ] || die "rodyn inverse ($threads threads) wrote $lines lines, expected $((ROWS + 1))"
  rm -f "$out"
  echo "$t"
}

RESULTS="$W/results.txt"
: > "$RESULTS"
# Warm the page cache (the states file was just written; this also reads it once).
cat "$F" > /dev/null
TIMEFORMAT='%R'
READ_S="$( { time cat "$F" > /dev/null; } 2>&1 )"
for r in $(seq 1 "$RUNS"); do
  if [ $((r % 2)) = 1 ]; then order="1 2"; else order="2 1"; fi
  for t in $order; do
    say "round $r/$RUNS: $t thread(s) (load $(cut -d' ' -f1 /proc/loadavg))"
    echo "$r $t $(run_inverse "$t")" >> "$RESULTS"
  done
done

# Where the time goes, by a CPU profile of one 1-thread run (perf, when it works here).
PROFILE_TXT="$W/profile.txt"
: > "$PROFILE_TXT"
if [ "${PROFILE:-1}" = 1 ] && command -v perf >/dev/null && perf stat -e task-clock true >/dev/null 2>&1; then
  say "profiling one 1-thread run (perf record; PROFILE=0 skips this)"
  if RAYON_NUM_THREADS=1 perf record -q -o "$W/perf.data" -- "$RODYN" inverse ur5 --states "$F" \
       --output "$W/out.prof.csv" >/dev/null 2>&1; then
    perf report -i "$W/perf.data" --no-children --sort symbol --stdio -g none 2>/dev/null > "$PROFILE_TXT" || : > "$PROFILE_TXT"
  fi
  rm -f "$W/perf.data" "$W/out.prof.csv"
fi

say "rodyn bench ur5 --only rnea (1000 random states, thread CPU time)"
BENCH_JSON="$("$RODYN" bench ur5 --only rnea --json --throughput "$ROWS")"
RNEA_NS="$(printf '%s' "$BENCH_JSON" | python3 -c 'import json,sys; print(json.load(sys.stdin)["rnea"]["median_ns"])')"
# In-memory throughput of the same number of RNEA calls on 1 thread and on every core.
MEM_1="$(printf '%s' "$BENCH_JSON" | python3 -c 'import json,sys; print(json.load(sys.stdin)["throughput"]["states_per_s"]["1"])')"
MEM_ALL="$(printf '%s' "$BENCH_JSON" | python3 -c 'import json,sys; d=json.load(sys.stdin)["throughput"]["states_per_s"]; print(d[max(d, key=int)])')"
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
CPU="$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)"
COMMIT="$(cd "$REPO" && git rev-parse --short HEAD 2>/dev/null || echo '?')"
DIRTY="$(cd "$REPO" && git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo ' (with uncommitted changes)' || true)"

export META_DATE="$DATE" META_COMMIT="$COMMIT$DIRTY" META_CPU="$CPU" META_NPROC="$(nproc)" \
  META_LOAD_BEFORE="$LOAD_BEFORE" META_LOAD_AFTER="$LOAD_AFTER" META_ROWS="$ROWS" META_RUNS="$RUNS" \
  META_SIZE_MB="$SIZE_MB" META_RNEA_NS="$RNEA_NS" META_READ_S="$READ_S" META_MEM_1="$MEM_1" META_MEM_ALL="$MEM_ALL"
python3 - "$RESULTS" "$PROFILE_TXT" <<'EOF'
import os, statistics, sys
m = {k[5:].lower(): v for k, v in os.environ.items() if k.startswith("META_")}
rows, runs = int(m["rows"]), int(m["runs"])
res = {}  # (round, threads) -> (wall, user, sys)
for line in open(sys.argv[1]):
    r, t, wall, user, sys_ = line.split()
    res[(int(r), int(t))] = (float(wall), float(user), float(sys_))
med = statistics.median
print(f"""# rodyn inverse: batch throughput, ur5 (6 DOF), {rows:,} states

* date: {m['date']}, rodyn commit {m['commit']}
* command: `RUNS={runs} ROWS={rows} bench/throughput.sh`
* machine: {m['cpu']}, {m['nproc']} CPUs; load average (1, 5, 15 min) before: {m['load_before']}, after: {m['load_after']}
* input: {rows:,} rows of q1..q6, qd1..qd6, qdd1..qdd6 ({m['size_mb']} MB, shortest round-trip decimals), in the
  page cache (`cat` of the file: {float(m["read_s"]):.3f} s); output: tau1..tau6 to a file in the same folder
* each round runs `RAYON_NUM_THREADS=1` and `=2 rodyn inverse ur5 --states F --output OUT` (order flipped every round);
  wall time by bash's `time`

| round | threads | wall s | user s | sys s | states/s |
|---:|---:|---:|---:|---:|---:|""")
for r in range(1, runs + 1):
    for t in (1, 2):
        w, u, s = res[(r, t)]
        print(f"| {r} | {t} | {w:.2f} | {u:.2f} | {s:.2f} | {rows / w:,.0f} |")
w1 = [res[(r, 1)][0] for r in range(1, runs + 1)]
w2 = [res[(r, 2)][0] for r in range(1, runs + 1)]
sp = [a / b for a, b in zip(w1, w2)]
rnea_s = float(m["rnea_ns"]) * 1e-9 * rows
print(f"""
| threads | states/s (median of {runs}) | wall s (median) |
|---:|---:|---:|
| 1 | {rows / med(w1):,.0f} | {med(w1):.2f} |
| 2 | {rows / med(w2):,.0f} | {med(w2):.2f} |

speed-up 2 threads / 1 thread (per round, wall-time ratio): **{med(sp):.2f}** (min–max {min(sp):.2f}–{max(sp):.2f}; rounds: {' '.join(f'{x:.2f}' for x in sp)})

where the one-thread time goes: RNEA alone is `rodyn bench ur5 --only rnea` = {float(m['rnea_ns']):.0f} ns per call
(median, thread CPU time, warm) × {rows:,} = **{rnea_s:.2f} s**, i.e. **{100 * rnea_s / med(w1):.0f} %** of the one-thread wall
time ({med(w1):.2f} s); the other **{med(w1) - rnea_s:.2f} s** ({100 * (1 - rnea_s / med(w1)):.0f} %) is reading and parsing the CSV,
formatting and writing the output. `rodyn inverse` runs a pipeline: the thread pool parses, computes and formats
chunk k (16 Ki rows) while one thread splits the CSV records of chunk k + 1 and writes chunk k − 1; the record
splitting (csv_core) and the writing stay sequential.

the same {rows:,} RNEA calls in memory (`rodyn bench ur5 --only rnea --throughput {rows}`, wall time, no I/O):
1 thread **{float(m['mem_1']):,.0f}** states/s, all threads **{float(m['mem_all']):,.0f}** states/s,
speed-up **{float(m['mem_all']) / float(m['mem_1']):.2f}**.""")

# The profile, grouped by what the functions do.
groups = [
    ("RNEA (rodyn::algorithms, spatial algebra)", ("rodyn::algorithms", "rodyn::spatial", "rnea", "nalgebra")),
    ("CSV reading and parsing (csv, str -> f64, trim)", ("csv_core::reader", "from_str", "dec2flt", "read_chunk",
                                                        "byte_record", "string_record", "trim", "ByteRecord", "StringRecord",
                                                        "csv::reader")),
    ("number formatting and CSV writing (ryu, csv writer)", ("ryu", "csv_core::writer", "csv::writer", "serialize",
                                                             "Serializer", "write")),
    ("memory allocation (per-row records)", ("malloc", "free", "calloc", "realloc", "memmove", "memcpy", "memset")),
]
totals, other, seen = {g[0]: 0.0 for g in groups}, 0.0, False
for line in open(sys.argv[2]):
    parts = line.split(None, 2)
    if len(parts) < 3 or not parts[0].endswith("%") or line.lstrip().startswith("#"):
        continue
    try:
        pct = float(parts[0][:-1])
    except ValueError:
        continue
    seen = True
    sym = parts[2]
    for name, keys in groups:
        if any(k in sym for k in keys):
            totals[name] += pct
            break
    else:
        other += pct
if seen:
    print("\nCPU profile of one 1-thread run (`perf record`, samples grouped by function name):\n")
    print("| part | share of samples |")
    print("|---|---:|")
    for name, _ in groups:
        print(f"| {name} | {totals[name]:.0f} % |")
    print(f"| other (kernel I/O, rayon, main loop) | {other:.0f} % |")
EOF
