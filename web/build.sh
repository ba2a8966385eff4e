#!/usr/bin/env bash
# Build the editor as a web page into target/web (or the folder given): the wasm32 build of the `ratbez-editor`
# binary (profile `web`: release with fat LTO), `wasm-bindgen --target web`, `wasm-opt` (binaryen: the one on
# the PATH, else npm's `binaryen` package installed under target/web-tools; skipped without npm), the page
# and the example documents (for `?doc=assets/….json`). Serve the folder with any static server, e.g.
#   python3 -m http.server -d target/web 8080      then open http://127.0.0.1:8080/
# Needs the wasm32-unknown-unknown target (added with rustup if missing) and wasm-bindgen-cli at the version
# of the `wasm-bindgen` crate in Cargo.lock (installed with cargo if missing; nothing is downloaded at
# build time but crates).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/target/web}
cd "$root"

if command -v rustup >/dev/null && ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    rustup target add wasm32-unknown-unknown
fi
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [ "$have" != "$want" ]; then
    echo "installing wasm-bindgen-cli $want (found: ${have:-none})" >&2
    cargo install wasm-bindgen-cli --version "$want"
fi

# Panic messages name their source file: without the build machine's folders (the crate registry's and this
# checkout's) those names are shorter, and the page does not show where it was built.
# cargo splits these flags at white space, so a folder with a space in its name is left as it is.
registry=${CARGO_HOME:-$HOME/.cargo}/registry/src
remap=""
for prefix in "$root/" "$registry"/*/; do
    case "$prefix" in *[[:space:]]*) continue ;; esac
    [ -d "$prefix" ] && remap="$remap --remap-path-prefix=$prefix="
done
# Added to `.cargo/config.toml`'s flags for the target (cargo joins the two lists).
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$remap" \
    cargo build --target wasm32-unknown-unknown --profile web -p ratbez-editor --bin ratbez-editor
rm -rf "$out"
mkdir -p "$out/assets"
wasm-bindgen --target web --no-typescript --out-dir "$out" --out-name ratbez \
    target/wasm32-unknown-unknown/web/ratbez-editor.wasm
opt=$(command -v wasm-opt || true)
tools=$root/target/web-tools
if [ -z "$opt" ] && command -v npm >/dev/null; then
    [ -x "$tools/node_modules/.bin/wasm-opt" ] || npm install -s --no-audit --no-fund --prefix "$tools" binaryen@132
    opt=$tools/node_modules/.bin/wasm-opt
fi
if [ -n "$opt" ]; then
    before=$(stat -c %s "$out/ratbez_bg.wasm")
    # The features the wasm32 build enables: rustc's defaults and `.cargo/config.toml`'s SIMD (wasm-opt refuses
    # what it was not told of).
    "$opt" -Oz --strip-debug --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
        --enable-mutable-globals --enable-reference-types --enable-multivalue \
        "$out/ratbez_bg.wasm" -o "$out/ratbez_bg.opt.wasm"
    mv "$out/ratbez_bg.opt.wasm" "$out/ratbez_bg.wasm"
    echo "wasm-opt -Oz: $before -> $(stat -c %s "$out/ratbez_bg.wasm") bytes" >&2
else
    echo "no wasm-opt (binaryen) and no npm: the wasm is not optimised further" >&2
fi
cp web/index.html "$out/"
cp assets/*.json "$out/assets/"
size=$(stat -c %s "$out/ratbez_bg.wasm")
echo "built $out: ratbez_bg.wasm $size bytes ($(awk "BEGIN { printf \"%.2f\", $size / 1048576 }") MiB)" >&2
