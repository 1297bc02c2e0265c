#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine (as root): install the dependencies, build popup90,
# check the shipped example and render its print STL into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
example=${1:-tree}
./build/generator/popup90 check "examples/$example/$example.popup.json"
./build/generator/popup90 render "examples/$example/$example.popup.json" -o "out/$example/$example.stl"
echo "quickstart: out/$example/$example.stl (print it flat), out/$example/$example.scad (open it in OpenSCAD)"
