#!/usr/bin/env bash
# Regenerates the README gallery: previews and report figures of the shipped examples, into
# examples/NAME/, and the calibration plate's preview into examples/calibrate/ (after
# scripts/build.sh and scripts/make_targets.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
for ex in single tree bunny torus tower; do
  out="build/gallery/$ex"
  ./build/generator/popup90 render "examples/$ex/$ex.popup.json" -q -o "$out/$ex.stl" --force --previews --verify > /dev/null
  cp "$out/$ex.folded.png" "examples/$ex/$ex.folded.png"
  cp "$out/$ex.print.png" "examples/$ex/$ex.print.png"
  python3 - "$out/$ex.report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
f = r["flat_print"]
cells = [r["design"], f"{r['components']}", f"{f['volume_mm3']:.0f}", f"{f['height_mm']:.2f}"]
if "table1" in r:
    cells += [f"{r['table1']['target_height_mm']:.1f}", f"{r['table1']['ratio']:.2f}",
              f"{100 * r['coverage']['surface']['front']:.0f} %", f"{100 * r['coverage']['coverage']:.0f} %"]
else:
    cells += ["-", "-", "-", "-"]
cells.append(f"{r['fold_check']['closest']['clearance_mm']:.2f} mm" if "closest" in r["fold_check"] else "-")
print("| " + " | ".join(cells) + " |")
PY
done
mkdir -p examples/calibrate
./build/generator/popup90 calibrate -q -o build/gallery/calibrate --force --preview > /dev/null
cp build/gallery/calibrate/calibrate.png examples/calibrate/calibrate.png
