#!/usr/bin/env bash
# Interop check: every asset exported by the ratbez CLI, read back by OpenCASCADE (cadquery-ocp-novtk)
# and ezdxf, compared with ratbez's own evaluation of the document. Needs python3 with
# cadquery-ocp-novtk and ezdxf.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! python3 -c "import OCP, ezdxf" 2>/dev/null; then
    echo "interop: OpenCASCADE for Python is missing: pip install cadquery-ocp-novtk ezdxf" >&2
    exit 1
fi
cargo build -q --bin ratbez
bin=target/debug/ratbez
out=target/interop
mkdir -p "$out"
uv="0:0,0.25:0.5,0.7:0.9,1:1,0.5:0.1"
# The same (s, t) on triangles: barycentric (s, (1 - s) t, (1 - s)(1 - t)).
bary="0:0:1,0.25:0.375:0.375,0.7:0.27:0.03,1:0:0,0.5:0.05:0.45"
start=$(date +%s)
for doc in assets/*.json; do
    name=$(basename "$doc" .json)
    "$bin" eval "$doc" --at 0,0.25,0.5,0.75,1 --at-uv "$uv" --at-bary "$bary" > "$out/$name.eval.json" 2>/dev/null
    for ext in step igs; do
        "$bin" export "$doc" -o "$out/$name.$ext" > /dev/null
        python3 tests/interop/occt_check.py "$doc" "$out/$name.$ext" "$out/$name.eval.json"
    done
    "$bin" export "$doc" -o "$out/$name.dxf" > /dev/null 2>&1
    python3 tests/interop/ezdxf_check.py "$doc" "$out/$name.dxf" "$out/$name.eval.json"
done
# Real files' B-splines through import → fair → export: the same knots and poles, C^(p−k) at every knot.
for file in tests/fixtures/occt-shapes.step tests/fixtures/occt-shapes.igs tests/fixtures/ezdxf-curves.dxf tests/fixtures/real/*.dxf; do
    name=$(basename "$file")
    scale=$("$bin" import "$file" -o "$out/$name.json" 2>/dev/null | python3 -c "import json, sys; print(json.load(sys.stdin)['scale'])")
    "$bin" fair "$out/$name.json" -o "$out/$name.faired.json" > /dev/null
    "$bin" export "$out/$name.faired.json" -o "$out/faired-$name" > /dev/null 2>&1
    python3 tests/interop/bspline_round_trip.py "$file" "$out/faired-$name" "$scale"
done
# Trimmed faces through import → fair → export: OpenCASCADE's face areas are ratbez's trimmed areas.
for file in tests/fixtures/occt-trimmed.step tests/fixtures/occt-trimmed-no-pcurves.step tests/fixtures/occt-trimmed.igs tests/fixtures/occt-trimmed-brep.igs; do
    name=$(basename "$file" | tr . -)
    "$bin" import "$file" -o "$out/$name.json" > /dev/null 2>&1
    "$bin" fair "$out/$name.json" -o "$out/$name.faired.json" > /dev/null
    "$bin" analyse "$out/$name.faired.json" > "$out/$name.analyse.json"
    for ext in step igs; do
        "$bin" export "$out/$name.faired.json" -o "$out/$name.faired.$ext" > /dev/null
        python3 tests/interop/trim_check.py "$out/$name.faired.$ext" "$out/$name.analyse.json"
    done
done
echo "interop: done in $(( $(date +%s) - start )) s"
