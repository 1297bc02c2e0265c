#!/bin/sh
# popup90 bad-input corpus: a prusa-slicer that misbehaves as FAKE_SLICER says: "hang", "empty"
# (empty G-code) or "estimate" (G-code whose filament estimate is not a number).
case "$1" in --info) echo "manifold = yes"; exit 0;; --help) echo "PrusaSlicer-2.5.0"; exit 0;; esac
out=""
while [ $# -gt 0 ]; do
  if [ "$1" = "-o" ]; then out="$2"; fi
  shift
done
case "$FAKE_SLICER" in
  hang) echo $$ > fake_tool.pid; exec sleep 100000;;
  empty) : > "$out";;
  estimate) printf 'G1 X1 Y1\n; estimated printing time (normal mode) = 1m 2s\n; filament used [mm] = lots\n; filament used [g] = 0.1\n' > "$out";;
esac
exit 0
