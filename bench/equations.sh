#!/usr/bin/env bash
# equations.sh — derivation time and peak memory of `rodyn equations` (closed-form D, h, C, τ).
#
#   bench/equations.sh [OUT.md]
#
# Builds rodyn once (`cargo build --release -p rodyn-cli`), then for each model and parameter
# mode runs `/usr/bin/time -v rodyn equations MODEL --params MODE --what all --format text`
# (output to /dev/null) and reports wall time, user+system CPU time and the maximum resident set
# size, with the number of printed terms of τ (every `+`/`-` separated term, nested ones too). Models: the
# lecture's two-link arm, finger-edu (3R URDF), scara (RRPR DH) and the Puma 560 in standard
# (models/puma560.toml) and modified DH (models/puma560-akb.toml).
#
# Then the generated code: for two-link, finger-edu (3 DOF), ur5 and the Puma 560, writes
# `rodyn equations MODEL --format rust` (τ) into a timing program compiled with
# `rustc -C opt-level=3` (no target-cpu flags, like rodyn's release build), which runs τ over 1000
# random states (q, q̇, q̈ in [−2, 2], xorshift seed 1) REPS (21) times and reports the median
# wall time per call; next to it RNEA's median per call from `rodyn bench MODEL --only rnea`
# (thread CPU time, 1000 random states), and the generated τ's operation counts.
# Markdown to stdout, or to OUT.md.
#
# Env: CARGO_TARGET_DIR.
set -euo pipefail

die() { echo "equations: error: $*" >&2; exit 1; }
say() { echo "equations: $*" >&2; }

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/.." && pwd)"
OUT="${1:-}"
[ -x /usr/bin/time ] || die "/usr/bin/time (GNU time) is needed for the memory figures"

say "building rodyn (release)"
(cd "$REPO" && cargo build --release -p rodyn-cli >&2) || die "cargo build failed"
BIN="${CARGO_TARGET_DIR:-$REPO/target}/release/rodyn"
[ -x "$BIN" ] || die "no binary at $BIN"

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

report() {
  echo "| model | params | wall (s) | CPU (s) | max RSS (MB) | printed terms of τ1..τ6 (nested included) |"
  echo "|---|---|---:|---:|---:|---:|"
  for spec in two-link finger-edu scara "$REPO/models/puma560.toml" "$REPO/models/puma560-akb.toml"; do
    name="$(basename "$spec" .toml)"
    for mode in numeric symbolic; do
      if [ "$name" = finger-edu ] && [ "$mode" = symbolic ]; then continue; fi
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

codegen_report() {
  echo "| model | generated τ: mul, add, neg, sin/cos | generated τ (ns/call) | RNEA (ns/call) | generated / RNEA |"
  echo "|---|---|---:|---:|---:|"
  for spec in two-link finger-edu ur5 "$REPO/models/puma560.toml"; do
    name="$(basename "$spec" .toml)"
    say "generated code: $name"
    "$BIN" equations "$spec" --format rust >"$TMP/gen.rs" 2>"$TMP/ops.txt" || die "codegen $name failed"
    ops="$(grep '^operations: tau:' "$TMP/ops.txt" | sed 's/operations: tau: //')"
    n="$(grep -o 'pub fn tau(q: &\[f64; [0-9]*\]' "$TMP/gen.rs" | grep -o '[0-9]*\]$' | tr -d ']')"
    cat >"$TMP/main.rs" <<RS
include!("gen.rs");
fn main() {
    const N: usize = $n;
    let mut x: u64 = 1;
    let mut next = || { x ^= x << 13; x ^= x >> 7; x ^= x << 17; (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0 };
    let states: Vec<[[f64; N]; 3]> = (0..1000).map(|_| [[0.0; N]; 3].map(|v| v.map(|_| next()))).collect();
    let mut times = vec![];
    let mut sink = 0.0;
    for _ in 0..21 {
        let t = std::time::Instant::now();
        for _ in 0..100 {
            for s in &states {
                let s = std::hint::black_box(s);
                sink += tau(&s[0], &s[1], &s[2])[0];
            }
        }
        times.push(t.elapsed().as_nanos() as f64 / 100_000.0);
    }
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    std::hint::black_box(sink);
    println!("{:.1}", times[10]);
}
RS
    rustc --edition 2021 -C opt-level=3 -o "$TMP/timing" "$TMP/main.rs" 2>"$TMP/rustc.txt" || die "rustc failed: $(cat "$TMP/rustc.txt")"
    gen_ns="$("$TMP/timing")"
    rnea_ns="$("$BIN" bench "$spec" --only rnea --json 2>/dev/null | grep -A2 '"rnea"' | grep median_ns | grep -o '[0-9.]*')"
    printf '| %s | %s | %s | %.1f | %.2f |\n' "$name" "$ops" "$gen_ns" "$rnea_ns" "$(echo "$gen_ns / $rnea_ns" | bc -l)"
  done
}

if [ -n "$OUT" ]; then
  { echo "# rodyn equations: derivation time and memory, generated code"; echo; echo "\`bench/equations.sh\` on $(date -u +%Y-%m-%d), $(nproc) cores."; echo; report; echo; codegen_report; } >"$OUT"
  say "wrote $OUT"
else
  report
  echo
  codegen_report
fi
