#!/usr/bin/env bash
# Builds the web sandbox into dist/ (or the folder given): index.html, the
# app as WebAssembly with its JavaScript glue, and a service worker that
# keeps the site for offline use. Installs what it needs when missing, each
# at the version pinned in this repository:
#   - the wasm32-unknown-unknown target (rustup);
#   - wasm-bindgen's generator at Cargo.lock's wasm-bindgen version
#     (web/bindgen, built with its own Cargo.lock);
#   - wasm-opt from npm's binaryen, and playwright-core for the web tests
#     (web/package-lock.json).
# Copy dist/ to any static host, or try it: python3 -m http.server -d dist
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
out=${1:-$root/dist}
tools=$root/target/web-tools
mark=.treestep-site

# The wasm-bindgen crate the app links and the generator must agree exactly.
want=$(awk '$0 == "name = \"wasm-bindgen\"" { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
have=$(awk '$0 == "name = \"wasm-bindgen-cli-support\"" { getline; gsub(/version = |"/, ""); print; exit }' web/bindgen/Cargo.lock)
if [ "$want" != "$have" ]; then
  echo "web/build.sh: Cargo.lock has wasm-bindgen $want but web/bindgen pins $have; set web/bindgen/Cargo.toml to =$want and run cargo update there" >&2
  exit 1
fi

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
cargo build --quiet --release --locked --manifest-path web/bindgen/Cargo.toml --target-dir "$tools"
if [ ! -x web/node_modules/.bin/wasm-opt ] || ! cmp -s web/package-lock.json web/node_modules/.package-lock.json; then
  (cd web && npm ci --no-audit --no-fund --loglevel=error)
fi

cargo build --locked --profile web --target wasm32-unknown-unknown --no-default-features --features app --bin treestep

# A fresh folder beside the old, swapped in at the end: a failed build
# leaves the last good site as it was.
if [ -e "$out" ] && [ ! -e "$out/$mark" ] && [ -n "$(ls -A "$out" 2>/dev/null)" ]; then
  echo "web/build.sh: $out is not a site this script built; leaving it alone (choose another folder)" >&2
  exit 1
fi
new=$(mktemp -d "$(dirname "$out")/.$(basename "$out").new-XXXXXX")
trap 'rm -rf "$new"' EXIT
"$tools/release/treestep-bindgen" target/wasm32-unknown-unknown/web/treestep.wasm "$new"
# -Oz: the smallest module. The features allowed are the ones the module
# says it uses (its target_features section).
web/node_modules/.bin/wasm-opt -Oz "$new/treestep_bg.wasm" -o "$new/treestep_bg.wasm"
cp web/index.html "$new/"
version=$(cat "$new/index.html" "$new/treestep.js" "$new/treestep_bg.wasm" | sha256sum | cut -c1-16)
sed "s/@VERSION@/$version/" web/sw.js > "$new/sw.js"
echo "$version" > "$new/$mark"
chmod 755 "$new"

if [ -e "$out" ]; then
  old=$(mktemp -d "$(dirname "$out")/.$(basename "$out").old-XXXXXX")
  rmdir "$old"
  mv "$out" "$old"
  mv "$new" "$out"
  rm -rf "$old"
else
  mv "$new" "$out"
fi
trap - EXIT
sizes=$(cd "$out" && for f in index.html treestep.js treestep_bg.wasm sw.js; do gzip -9 -c "$f" | wc -c; done | awk '{ s += $1 } END { print s }')
echo "web/build.sh: wrote $out ($version): $(du -sh "$out" | cut -f1), $((sizes / 1024)) KB gzip-compressed"
