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
# (models/puma560.toml) and modified DH (models/puma560-akb.toml). Markdown to stdout, or to OUT.md.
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

if [ -n "$OUT" ]; then
  { echo "# rodyn equations: derivation time and memory"; echo; echo "\`bench/equations.sh\` on $(date -u +%Y-%m-%d), $(nproc) cores."; echo; report; } >"$OUT"
  say "wrote $OUT"
else
  report
fi
