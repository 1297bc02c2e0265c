#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine (as root): install the dependencies, build popup90,
# make the example targets, and turn the bunny example into its print STL, its parametric .scad,
# its flat pattern (SVG), PNG previews, G-code and fabrication report in out/bunny/.
# `quickstart.sh NAME` does it for another example; `quickstart.sh auto` lays the bunny out with
# popup90 auto first (out/auto-bunny/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
bash scripts/make_targets.sh
example=${1:-bunny}
design="examples/$example/$example.popup.json"
dir="out/$example"
if [ "$example" = auto ]; then
  # The same bunny laid out by popup90 auto instead of by hand.
  example=auto-bunny dir=out/auto-bunny design=out/auto-bunny/auto-bunny.popup.json
  mkdir -p "$dir"
  ./build/generator/popup90 auto examples/bunny/bunny.off --size 90 -o "$design" --force
fi
./build/generator/popup90 check "$design"
# Print STL and 3MF, flat pattern (SVG), previews (PNG), fold and printability check, G-code and
# the fabrication report.
./build/generator/popup90 render "$design" --engine native -o "$dir/$example.stl" --force --previews --verify --slice
echo "quickstart: $dir/$example.stl (print it flat; also .3mf, .gcode), $dir/$example.scad (open it in OpenSCAD),"
echo "  $dir/$example.svg (flat pattern), $dir/$example.folded.png, $dir/$example.print.png, $dir/$example.report.md"
