#!/usr/bin/env bash
# Rebuilds three.bundle.min.js, the three.js the viewer page inlines (`rodyn view`, `simulate --html`):
# three (npm, pinned below) and its OrbitControls, the exports of entry.js only, bundled and
# minified by esbuild (npm) into one classic script that defines the global `THREE`.
# three.js ships no minified single-file build any more (build/three.module.js imports
# three.core.js), hence the bundle. Needs node and npm; writes only this folder.
set -euo pipefail
cd "$(dirname "$0")"
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.25.12
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp entry.js "$work/"
(
  cd "$work"
  npm init -y >/dev/null
  npm install --no-audit --no-fund --silent "three@$THREE_VERSION" "esbuild@$ESBUILD_VERSION"
  npx esbuild entry.js --bundle --minify --format=iife --global-name=THREE --legal-comments=none \
    --target=es2020 --outfile=out.js --log-level=warning
  cp node_modules/three/LICENSE LICENSE-three.txt
)
{
  echo "/* three.js $THREE_VERSION (https://threejs.org, MIT licence: LICENSE-three.txt) with OrbitControls;"
  echo "   the exports of entry.js bundled by esbuild $ESBUILD_VERSION (build.sh). */"
  cat "$work/out.js"
} > three.bundle.min.js
cp "$work/LICENSE-three.txt" LICENSE-three.txt
if grep -qi '</script' three.bundle.min.js; then
  echo "three.bundle.min.js contains </script: it cannot be inlined" >&2
  exit 1
fi
echo "three.bundle.min.js: $(wc -c < three.bundle.min.js) bytes"
