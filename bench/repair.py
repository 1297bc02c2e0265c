#!/usr/bin/env python3
"""popup90 benchmark of target repair (SPEC §7, issue 15): `init --size 90` on the dirty meshes of
Debian's libcgal-demo (self-intersecting or open), then `add --on base` and a native render.

Usage: python3 bench/repair.py [--repeat N]   (from the repository, after scripts/build.sh)
Writes bench/REPAIR.md: per mesh its triangles, the repair init chose, how far it moved the surface,
init's wall time (median of N) and peak memory, and whether the render is one closed manifold piece.
"""
import argparse, os, re, statistics, sys, tarfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import POPUP, ROOT, WORK, run  # noqa: E402

MESHES = ["bull", "camel", "cow", "diplodocus", "elk", "ChineseDragon-10kv", "head"]
BOUND = 10.0  # s for a 50k-triangle mesh (issue 15)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    work = os.path.join(WORK, "repair")
    os.makedirs(work, exist_ok=True)
    rows = []
    with tarfile.open("/usr/share/doc/libcgal-dev/data.tar.gz") as t:
        for name in MESHES:
            mesh = os.path.join(work, name + ".off")
            with open(mesh, "wb") as f:
                f.write(t.extractfile(f"data/meshes/{name}.off").read())
            with open(mesh) as f:
                words = f.read().split()
            faces = int(words[2] if words[0] == "OFF" else words[1])
            design = os.path.join(work, name + ".popup.json")
            res = [run([POPUP, "init", "-o", design, "--target", mesh, "--size", "90", "--force"], 600)
                   for _ in range(a.repeat)]
            out = res[-1][2]
            if res[-1][3] != 0:
                rows.append((name, faces, "refused: " + out.strip().splitlines()[-1], "-", "-", "-", "-"))
                continue
            m = re.search(r"repaired: [^:]*: (.*?)(?:, surface moved at most ([0-9.]+) mm)?\n", out)
            how, moved = (m.group(1), m.group(2) or "0") if m else ("none", "0")
            run([POPUP, "add", design, "--on", "base"], 60)
            stl = os.path.join(work, "out_" + name, name + ".stl")
            r = run([POPUP, "render", design, "--engine", "native", "-q", "-o", stl, "--force"], 600)
            w = re.search(r"wrote .*?\.stl: (\d+) triangles, (\d+) components?", r[2])
            print_ok = r[3] == 0 and w and w.group(2) == "1"
            rows.append((name, faces, how, moved, statistics.median(x[0] for x in res), max(x[1] for x in res),
                         "one closed manifold piece" if print_ok else "FAILED"))
            print(f"{name:20s} {faces:6d} {rows[-1][4]:6.2f} s  {how}  moved {moved} mm  {rows[-1][6]}", flush=True)
    with open(os.path.join(ROOT, "bench", "REPAIR.md"), "w") as f:
        f.write("# Target repair benchmark\n\n")
        f.write("Command: `python3 bench/repair.py` — `popup90 init --target MESH --size 90` (median of "
                f"{a.repeat}), then `add --on base` and `render --engine native`. Meshes: Debian libcgal-demo's "
                "`data/meshes/`. Bound: a 50k-triangle mesh repaired in ≤ 10 s.\n\n")
        f.write("| mesh | triangles | repair | surface moved (mm) | init (s) | peak memory (MiB) | render |\n")
        f.write("|---|---|---|---|---|---|---|\n")
        for n, tri, how, moved, dt, mem, ok in rows:
            f.write(f"| {n} | {tri} | {how} | {moved} | {dt if isinstance(dt, str) else f'{dt:.2f}'} | "
                    f"{mem if isinstance(mem, str) else f'{mem:.0f}'} | {ok} |\n")
    if any(r[6] != "one closed manifold piece" for r in rows):
        sys.exit("bench: a repaired mesh did not render to one piece")


if __name__ == "__main__":
    main()
