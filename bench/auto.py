#!/usr/bin/env python3
"""popup90 auto over real meshes (issue 16): front surface coverage, Table 1 ratio, components, seconds.

Usage: python3 bench/auto.py [--ratio R] [--only NAME] [--held-out]   (after scripts/build.sh)
Meshes: npm's Stanford bunny (examples/bunny/bunny.off, made by scripts/make_targets.sh) and
Debian libcgal-demo's meshes (data.tar.gz), each `popup90 auto MESH --size 90` with the orientation
chosen by auto; then `popup90 verify` (fold check and printability) and a native render whose
report gives the figures (SPEC section 7). Writes bench/AUTO.md.
"""
import argparse, json, os, platform, statistics, subprocess, sys, tarfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
POPUP = os.path.join(ROOT, "build", "generator", "popup90")
WORK = os.path.join(ROOT, "build", "bench_auto")
DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
# Meshes the search was not tuned on (--held-out): measured once its figures were set.
HELD_OUT = ["man", "lion", "hand", "nefertiti", "helmet", "diplodocus", "dragknob", "fandisk", "femur", "head",
            "ChineseDragon-10kv", "blobby", "eight", "spool", "turbine", "tripod"]
CGAL_MESHES = ["elephant", "armadillo", "homer", "knot1", "double-torus-example", "bear", "cow", "camel", "dino",
               "elk", "bull", "pig", "triceratops", "mushroom", "cactus"]


def meshes(held_out=False):
    out = [] if held_out else [("bunny", os.path.join(ROOT, "examples", "bunny", "bunny.off"))]
    os.makedirs(WORK, exist_ok=True)
    with tarfile.open(DATA) as t:
        for name in HELD_OUT if held_out else CGAL_MESHES:
            path = os.path.join(WORK, name + ".off")
            if not os.path.exists(path):
                with open(path, "wb") as f:
                    f.write(t.extractfile("data/meshes/" + name + ".off").read())
            out.append((name, path))
    return out


def triangles(path):
    with open(path) as f:
        head = [w for line in f for w in line.split() if not line.startswith("#")][:4]
    return int(head[2]) if head[0] == "OFF" else int(head[1])


REF = os.path.join(ROOT, "..", "shared", "data", "reference")


def figures(design, name):
    """verify, then a native render whose report gives the figures (SPEC section 7)."""
    v = subprocess.run([POPUP, "verify", design], capture_output=True, text=True)
    stl = os.path.join(WORK, "out", name + ".stl")
    r = subprocess.run([POPUP, "render", design, "--engine", "native", "-o", stl, "--force"], capture_output=True,
                       text=True)
    rep = json.load(open(stl[:-4] + ".report.json")) if r.returncode == 0 else None
    return dict(front=rep["coverage"]["surface"]["front"] if rep else float("nan"),
                ratio=rep["table1"]["ratio"] if rep else float("nan"),
                components=len(json.load(open(design))["components"]),
                verify="clean" if v.returncode == 0 else "NOT clean",
                render="one closed manifold piece" if r.returncode == 0 else "failed")


def authors_rows():
    """The bunny at the authors' own ratio: their layout on their mesh, auto on their mesh and on npm's."""
    mesh, layout = os.path.join(REF, "bunny.stl"), os.path.join(REF, "bunny_layout.txt")
    if not (os.path.exists(mesh) and os.path.exists(layout)):
        return ["", f"The authors' bunny ({REF}) is absent: its rows are skipped."]
    theirs = os.path.join(WORK, "authors.popup.json")
    subprocess.run([POPUP, "import-layout", layout, "--base", "100,73.483635,44.757919", "--scale", "10", "--up", "y",
                    "--target", mesh, "-o", theirs, "--force"], check=True, capture_output=True)
    a = figures(theirs, "authors")
    rows = [("the authors' layout, their mesh", a, None)]
    for label, src, args in [("auto, their mesh", mesh, ["--scale", "10"]),
                             ("auto, npm's bunny", os.path.join(ROOT, "examples", "bunny", "bunny.off"),
                              ["--size", "90"])]:
        out = os.path.join(WORK, "authors_auto.popup.json")
        t0 = time.monotonic()
        subprocess.run([POPUP, "auto", src, "-o", out, "--ratio", f"{a['ratio']:.3f}", "--force", "-q"] + args,
                       check=True, capture_output=True)
        rows.append((label, figures(out, "authors_auto"), time.monotonic() - t0))
    lines = ["", f"The bunny at the authors' ratio (`popup90 auto ... --ratio {a['ratio']:.3f}`, their layout's own):", "",
             "| layout | components | front coverage | ratio | seconds | verify |", "|---|---|---|---|---|---|"]
    for label, x, sec in rows:
        lines.append(f"| {label} | {x['components']} | {x['front']:.3f} | {x['ratio']:.3f} | "
                     f"{'-' if sec is None else f'{sec:.1f}'} | {x['verify']}, {x['render']} |")
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ratio", type=float, default=0.35)
    ap.add_argument("--only", default="")
    ap.add_argument("--held-out", action="store_true", help="the meshes the search was not tuned on (AUTO_HELDOUT.md)")
    a = ap.parse_args()
    rows = []
    for name, path in meshes(a.held_out):
        if a.only and a.only not in name:
            continue
        design = os.path.join(WORK, name + ".popup.json")
        t0 = time.monotonic()
        p = subprocess.run([POPUP, "auto", path, "-o", design, "--size", "90", "--ratio", str(a.ratio), "--force", "-q"],
                           capture_output=True, text=True)
        seconds = time.monotonic() - t0
        if p.returncode != 0:
            rows.append((name, path, None, p.stderr.strip().splitlines()[-1]))
            continue
        v = subprocess.run([POPUP, "verify", design], capture_output=True, text=True)
        stl = os.path.join(WORK, "out", name + ".stl")
        r = subprocess.run([POPUP, "render", design, "--engine", "native", "-o", stl, "--force"], capture_output=True,
                           text=True)
        rep = json.load(open(stl[:-4] + ".report.json")) if r.returncode == 0 else None
        d = json.load(open(design))
        orient = next((l.split("orientation: ")[1].split(" (")[0] for l in p.stderr.splitlines()
                       if l.startswith("orientation: ")), "")
        rect = next((int(l.split(", ")[-1].split(" patches kept")[0]) for l in p.stderr.splitlines()
                     if "patches kept their rectangle" in l), 0)
        def seconds_of(word):
            return next((float(l.split(word + " ")[1].split(" s")[0]) for l in p.stderr.splitlines()
                         if l.strip().startswith("search")), float("nan"))
        search_s, confirm_s = seconds_of("search"), seconds_of("confirmation")
        bound = next((float(l.split("cover more than ")[1].split(" %")[0]) / 100 for l in p.stderr.splitlines()
                      if "cover more than " in l), float("nan"))
        rows.append((name, path, dict(front=rep["coverage"]["surface"]["front"] if rep else float("nan"),
                                      all=rep["coverage"]["surface"]["all"] if rep else float("nan"),
                                      ratio=rep["table1"]["ratio"] if rep else float("nan"),
                                      components=len(d["components"]), seconds=seconds,
                                      verify="clean" if v.returncode == 0 else "NOT clean",
                                      render="one closed manifold piece" if r.returncode == 0 else "failed",
                                      orientation=orient, bound=bound, rect=rect,
                                      search=search_s, confirm=confirm_s), ""))
        print(name, rows[-1][2], file=sys.stderr)
    fronts = [x[2]["front"] for x in rows if x[2]]
    lines = ["# popup90 auto: automatic layout over real meshes (issue 16)", "",
             f"Machine: {os.cpu_count()} cores; {platform.platform()}. Command: `python3 bench/auto.py --ratio {a.ratio}{' --held-out' if a.held_out else ''}`",
             "(each mesh `popup90 auto MESH --size 90`, orientation chosen by auto; seconds: the whole command, reading",
             "and repairing the mesh included, and of it the search (voxel model, orientations) and the confirmation",
             "(the real pipeline: build, fold check, printability); then `popup90 verify` and a native render, whose",
             "report gives the figures).",
             "The bound is the per-slab optimal staircase at the ratio cap (autolayout-notes 4.9,",
             "generator/src/layout/staircase_bound.cpp): no tree whose reliefs keep the cap covers more of the front.",
             "", "Rectangles: patches the target would not trim (their hinges miss it, or trimming would split",
             "them), kept whole as the builder's fallback and said in the report.",
             "", "| mesh | triangles | orientation chosen | components | rectangles | front coverage | bound | all surface | ratio | seconds | search + confirmation | verify |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, path, x, err in rows:
        if not x:
            lines.append(f"| {name} | {triangles(path)} | - | - | - | - | - | - | - | - | - | auto failed: {err} |")
            continue
        lines.append(f"| {name} | {triangles(path)} | {x['orientation']} | {x['components']} | {x['rect']} | {x['front']:.3f} | "
                     f"{x['bound']:.3f} | {x['all']:.3f} | {x['ratio']:.3f} | {x['seconds']:.1f} | "
                     f"{x['search']:.1f} + {x['confirm']:.1f} | {x['verify']}, {x['render']} |")
    if fronts:
        lines += ["", f"Median front coverage {statistics.median(fronts):.3f}, minimum {min(fronts):.3f} over {len(fronts)} "
                  f"meshes; every ratio <= {a.ratio}: {all(x[2]['ratio'] <= a.ratio + 1e-9 for x in rows if x[2])}."]
    if a.held_out:
        lines[0] += ", held out (meshes the search was not tuned on)"
    elif not a.only:
        lines += authors_rows()
    with open(os.path.join(ROOT, "bench", "AUTO_HELDOUT.md" if a.held_out else "AUTO.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
