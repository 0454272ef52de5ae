#!/usr/bin/env bash
# equations.sh — derivation time and peak memory of `rodyn equations` (closed-form D, h, C, τ).
#
#   bench/equations.sh [OUT.md]
#   bench/equations.sh --generation     # only the code-generation times (the last table)
#
# Builds rodyn once (`cargo build --release -p rodyn-cli`), then for each model and parameter
# mode runs `/usr/bin/time -v rodyn equations MODEL --params MODE --what all --format text`
# (output to /dev/null) and reports wall time, user+system CPU time and the maximum resident set
# size, with the number of printed terms of τ (every `+`/`-` separated term, nested ones too). Models: the
# lecture's two-link arm, finger-edu (3R URDF), scara (RRPR DH), the Puma 560 in standard
# (models/puma560.toml) and modified DH (models/puma560-akb.toml), and the Panda (9 joints, URDF).
#
# Then the operation counts of the generated functions (τ from the closed form, from the customized
# Newton–Euler recursion, and the one generated; M, h, g) for two-link, finger-edu (3R), scara,
# ur5, both Puma 560 tables and the Panda. Then the generated τ per call: for two-link, finger-edu
# (3 DOF), ur5 and the Puma 560, `rodyn equations MODEL --format rust` (τ) is compiled into a
# timing program with `rustc -C opt-level=3` (no target-cpu flags, like rodyn's release build)
# that runs τ over 1000 random states (q, q̇, q̈ in [−2, 2], xorshift seed 1) 21 times and prints
# the median thread CPU time per call; next to it RNEA's median per call from
# `rodyn bench MODEL --only rnea` (thread CPU time, 1000 random states). ROUNDS (3) interleaved
# rounds (every model's generated τ, then its RNEA, per round); best and median over the rounds.
# Then the time to generate code (defect 1 of issue 15): `/usr/bin/time -v rodyn equations MODEL
# --format c --what tau|all --form best|newton-euler` (output to /dev/null), wall time and max RSS,
# on the Panda (9 DOF), the dual Panda (19 DOF, models/urdf/dual_panda.urdf), the xArm7 and Baxter
# (19 DOF) of example-robot-data and a random 30-DOF tree with arbitrary rpy origins and axes
# (crates/rodyn/tests/fixtures/robots/). With --form best the closed form is tried within its
# budget (`--budget`, default `rodyn::symbolic::document::CLOSED_FORM_BUDGET`), then every function
# comes from the Newton–Euler form if it is over.
# Markdown to stdout, or to OUT.md.
#
# Env: CARGO_TARGET_DIR, ROUNDS.
set -euo pipefail

die() { echo "equations: error: $*" >&2; exit 1; }
say() { echo "equations: $*" >&2; }

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/.." && pwd)"
OUT="${1:-}"
ROUNDS="${ROUNDS:-3}"
[ "$ROUNDS" -ge 1 ] 2>/dev/null || die "ROUNDS must be a positive integer, got $ROUNDS"
[ -x /usr/bin/time ] || die "/usr/bin/time (GNU time) is needed for the memory figures"

say "building rodyn (release)"
(cd "$REPO" && cargo build --release -p rodyn-cli >&2) || die "cargo build failed"
BIN="${CARGO_TARGET_DIR:-$REPO/target}/release/rodyn"
[ -x "$BIN" ] || die "no binary at $BIN"

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

report() {
  echo "| model | params | wall (s) | CPU (s) | max RSS (MB) | printed terms of all τ_i (nested included) |"
  echo "|---|---|---:|---:|---:|---:|"
  for spec in two-link finger-edu scara "$REPO/models/puma560.toml" "$REPO/models/puma560-akb.toml" panda; do
    name="$(basename "$spec" .toml)"
    for mode in numeric symbolic; do
      if { [ "$name" = finger-edu ] || [ "$name" = panda ]; } && [ "$mode" = symbolic ]; then continue; fi
      say "$name --params $mode"
      /usr/bin/time -v "$BIN" equations "$spec" --params "$mode" --what all --format text \
        >"$TMP/out.txt" 2>"$TMP/time.txt" || die "rodyn equations $name --params $mode failed: $(cat "$TMP/time.txt")"
      wall="$(grep 'Elapsed (wall clock)' "$TMP/time.txt" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')"
      user="$(grep 'User time' "$TMP/time.txt" | awk '{print $NF}')"
      sys="$(grep 'System time' "$TMP/time.txt" | awk '{print $NF}')"
      rss="$(grep 'Maximum resident' "$TMP/time.txt" | awk '{print $NF}')"
      terms="$(grep '^tau' "$TMP/out.txt" | sed 's/^tau[0-9]* = //' | grep -o ' [-+] ' | wc -l)"
      terms=$((terms + $(grep -c '^tau' "$TMP/out.txt")))
      printf '| %s | %s | %.2f | %.2f | %.1f | %s |\n' "$name" "$mode" "$wall" "$(echo "$user + $sys" | bc -l)" \
        "$(echo "$rss / 1024" | bc -l)" "$terms"
    done
  done
}

# "M mul, A add, N neg, T sin/cos" of function $2 (tau, mass_matrix, h, gravity), form $3 (used,
# closed, ne), from the operations report $1.
ops_of() {
  local line
  line="$(grep "^operations: $2:" "$1")"
  case "$3" in
    used) echo "$line" | sed 's/^operations: [a-z_]*: \([^(]*\) (from the \([^;]*\);.*/\1 (\2)/' ;;
    closed) echo "$line" | sed 's/.*; closed form \([^;]*\);.*/\1/' ;;
    ne) echo "$line" | sed 's/.*; Newton–Euler \([^)]*\))$/\1/' ;;
  esac
}

ops_report() {
  echo "Operations of the generated functions (\`rodyn equations MODEL --format rust --what all\`): τ from the"
  echo "closed form (the cheaper of the expanded τ_i and D q̈ + h + C assembled, Horner + CSE), from the"
  echo "customized Newton–Euler recursion, and the one generated (the cheaper); M, h, g as generated."
  echo
  echo "| model | τ closed form | τ Newton–Euler | τ generated | M generated | h generated | g generated |"
  echo "|---|---|---|---|---|---|---|"
  for spec in two-link finger-edu scara ur5 "$REPO/models/puma560.toml" "$REPO/models/puma560-akb.toml" panda; do
    name="$(basename "$spec" .toml)"
    say "operations: $name"
    "$BIN" equations "$spec" --format rust --what all >/dev/null 2>"$TMP/ops.txt" || die "codegen $name failed"
    printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$name" "$(ops_of "$TMP/ops.txt" tau closed)" \
      "$(ops_of "$TMP/ops.txt" tau ne)" "$(ops_of "$TMP/ops.txt" tau used)" "$(ops_of "$TMP/ops.txt" mass_matrix used)" \
      "$(ops_of "$TMP/ops.txt" h used)" "$(ops_of "$TMP/ops.txt" gravity used)"
  done
}

CODEGEN_MODELS=(two-link finger-edu ur5 "$REPO/models/puma560.toml")

codegen_report() {
  local spec name n k r
  for spec in "${CODEGEN_MODELS[@]}"; do
    name="$(basename "$spec" .toml)"
    say "generated code: $name (compiling)"
    "$BIN" equations "$spec" --format rust >"$TMP/gen.rs" 2>"$TMP/ops-$name.txt" || die "codegen $name failed"
    n="$(grep -o 'pub fn tau(q: &\[f64; [0-9]*\]' "$TMP/gen.rs" | grep -o '[0-9]*\]$' | tr -d ']')"
    cat >"$TMP/main.rs" <<RS
include!("gen.rs");
#[repr(C)]
struct Timespec { sec: i64, nsec: i64 }
extern "C" { fn clock_gettime(clock: i32, t: *mut Timespec) -> i32; }
/// Thread CPU time (CLOCK_THREAD_CPUTIME_ID), s: the clock of \`rodyn bench\`.
fn cpu() -> f64 {
    let mut t = Timespec { sec: 0, nsec: 0 };
    unsafe { clock_gettime(3, &mut t) };
    t.sec as f64 + t.nsec as f64 * 1e-9
}
fn main() {
    const N: usize = $n;
    let mut x: u64 = 1;
    let mut next = || { x ^= x << 13; x ^= x >> 7; x ^= x << 17; (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0 };
    let states: Vec<[[f64; N]; 3]> = (0..1000).map(|_| [[0.0; N]; 3].map(|v| v.map(|_| next()))).collect();
    let mut times = vec![];
    let mut sink = 0.0;
    for _ in 0..21 {
        let t = cpu();
        for _ in 0..100 {
            for s in &states {
                let s = std::hint::black_box(s);
                sink += tau(&s[0], &s[1], &s[2])[0];
            }
        }
        times.push((cpu() - t) * 1e9 / 100_000.0);
    }
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    std::hint::black_box(sink);
    println!("{:.1}", times[10]);
}
RS
    rustc --edition 2021 -C opt-level=3 -o "$TMP/timing-$name" "$TMP/main.rs" 2>"$TMP/rustc.txt" || die "rustc failed: $(cat "$TMP/rustc.txt")"
  done
  # Interleaved rounds: each round times every model's generated τ, then its RNEA.
  for r in $(seq 1 "$ROUNDS"); do
    for spec in "${CODEGEN_MODELS[@]}"; do
      name="$(basename "$spec" .toml)"
      say "round $r: $name"
      "$TMP/timing-$name" >>"$TMP/gen-$name.txt"
      "$BIN" bench "$spec" --only rnea --json 2>/dev/null | grep -A3 '"rnea"' | grep median_ns | grep -o '[0-9.]*' >>"$TMP/rnea-$name.txt"
    done
  done
  echo "Generated τ per call against rodyn's RNEA on the same model, 1000 random states (q, q̇, q̈ in [−2, 2]),"
  echo "thread CPU time, medians of 21 repetitions per round; $ROUNDS interleaved rounds, best and median"
  echo "over the rounds (ratio: per round, then best and median). The generated τ is compiled with"
  echo "\`rustc -C opt-level=3\` (no target-cpu flags, like rodyn's release build)."
  echo
  echo "| model | generated τ: operations (form) | generated τ (ns/call) best / median | RNEA (ns/call) best / median | generated / RNEA best / median |"
  echo "|---|---|---:|---:|---:|"
  for spec in "${CODEGEN_MODELS[@]}"; do
    name="$(basename "$spec" .toml)"
    paste "$TMP/gen-$name.txt" "$TMP/rnea-$name.txt" | awk '{print $1 / $2}' >"$TMP/ratio-$name.txt"
    printf '| %s | %s | %s | %s | %s |\n' "$name" "$(ops_of "$TMP/ops-$name.txt" tau used)" \
      "$(best_median "$TMP/gen-$name.txt" 1)" "$(best_median "$TMP/rnea-$name.txt" 1)" "$(best_median "$TMP/ratio-$name.txt" 2)"
  done
}

# "best / median" of the numbers in file $1, $2 decimals.
best_median() {
  sort -g "$1" | awk -v d="$2" '{ v[NR] = $1 } END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.*f / %.*f", d, v[1], d, m }'
}

generation_report() {
  local fx="$REPO/crates/rodyn/tests/fixtures/robots" spec name what form
  echo "Time to generate C (\`rodyn equations MODEL --format c --what W --form F\`, /usr/bin/time -v):"
  echo "wall time, user CPU and max RSS; \"closed form\" says whether it was derived (within the budget)."
  echo
  echo "| model | dof | what | form | wall (s) | user (s) | max RSS (MB) | closed form |"
  echo "|---|---:|---|---|---:|---:|---:|---|"
  for spec in panda "$REPO/models/urdf/dual_panda.urdf" "$fx/xarm7.urdf" "$fx/baxter.urdf" "$fx/random30.urdf"; do
    name="$(basename "$spec" .urdf)"
    for what in tau all; do
      for form in best newton-euler; do
        say "generate: $name --what $what --form $form"
        /usr/bin/time -v "$BIN" equations "$spec" --format c --what "$what" --form "$form" \
          >"$TMP/gen.c" 2>"$TMP/time.txt" || die "rodyn equations $name failed: $(cat "$TMP/time.txt")"
        wall="$(grep 'Elapsed (wall clock)' "$TMP/time.txt" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')"
        user="$(grep 'User time' "$TMP/time.txt" | awk '{print $NF}')"
        rss="$(grep 'Maximum resident' "$TMP/time.txt" | awk '{print $NF}')"
        dof="$(grep -o '([0-9]* joints)' "$TMP/gen.c" | head -1 | tr -dc 0-9)"
        if grep -q 'closed form not derived' "$TMP/time.txt"; then cf=no; else cf=yes; fi
        printf '| %s | %s | %s | %s | %.2f | %.2f | %.1f | %s |\n' "$name" "$dof" "$what" "$form" "$wall" "$user" \
          "$(echo "$rss / 1024" | bc -l)" "$cf"
      done
    done
  done
}

if [ "${1:-}" = "--generation" ]; then
  generation_report
  exit 0
fi

if [ -n "$OUT" ]; then
  { echo "# rodyn equations: derivation time and memory, generated code"; echo; echo "\`bench/equations.sh\` on $(date -u +%Y-%m-%d), $(nproc) cores."; echo; report; echo; ops_report; echo; codegen_report; echo; generation_report; } >"$OUT"
  say "wrote $OUT"
else
  report
  echo
  ops_report
  echo
  codegen_report
  echo
  generation_report
fi
