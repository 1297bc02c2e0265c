#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine (as root): install the dependencies, build popup90,
# make the example targets, and turn the bunny example into its print STL, its parametric .scad,
# its flat pattern (SVG) and PNG previews in out/bunny/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
bash scripts/make_targets.sh
example=${1:-bunny}
design="examples/$example/$example.popup.json"
dir="out/$example"
./build/generator/popup90 check "$design"
./build/generator/popup90 render "$design" --engine native -o "$dir/$example.stl" --force
# Previews: the pop-up at 90 degrees with the target ghosted, and the flat print.
xvfb-run -a openscad -q -o "$dir/$example.png" --imgsize 1200,900 --viewall --autocenter \
  -D 'part="folded"' -D theta=90 -D show_target=true --camera=0,0,0,65,0,25,0 "$dir/$example.scad"
printf 'import("%s.stl");\n' "$example" > "$dir/.print_preview.scad"
xvfb-run -a openscad -q -o "$dir/$example.print.png" --imgsize 1200,900 --viewall --autocenter \
  --camera=0,0,0,35,0,15,0 "$dir/.print_preview.scad"
rm -f "$dir/.print_preview.scad"
echo "quickstart: $dir/$example.stl (print it flat), $dir/$example.scad (open it in OpenSCAD), $dir/$example.svg (flat pattern), $dir/$example.png, $dir/$example.print.png"
