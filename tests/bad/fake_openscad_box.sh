#!/bin/sh
# popup90 bad-input corpus: an openscad that renders a valid solid, but the wrong one: a 30 x 20 x 2 box.
case "$1" in --version) echo "OpenSCAD version 2021.01" >&2; exit 0;; --help) echo "usage" >&2; exit 0;; esac
here=$(dirname "$0")
while [ $# -gt 0 ]; do
  if [ "$1" = "-o" ]; then cp "$here/box30x20x2.stl" "$2"; fi
  shift
done
exit 0
