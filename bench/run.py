#!/usr/bin/env python3
"""popup90 benchmark: wall time, peak memory and output triangles per engine, and `generate` alone.

Usage: python3 bench/run.py [--timeout SECONDS] [--repeat N] [--only TEXT]   (after scripts/build.sh)
Designs: the prototype's bunny (../shared, skipped when absent), Debian libcgal-demo's bunny00.off
(75k triangles, 10 components), a synthetic design of 32 components over npm's bunny, 500 planar
components (the limits of issue 6; native only), and fine targets of 300k and 1M triangles
(issue 15, item 4: bench/fine_meshes.py; init --size 90, one component; native only).
Writes bench/RESULTS.md: its table (with --only, the rows of the designs whose title holds TEXT
replace or join the table's), keeping the sections that follow the table.
"""
import argparse, json, os, platform, re, signal, statistics, subprocess, sys, tarfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
POPUP = os.path.join(ROOT, "build", "generator", "popup90")
WORK = os.path.join(ROOT, "build", "bench")
SHARED = os.environ.get("POPUP90_SHARED", os.path.join(ROOT, "..", "shared"))


def run(cmd, timeout):
    """Runs cmd under GNU time; returns (seconds, peak RSS in MiB, stdout+stderr, status)."""
    t0 = time.monotonic()
    # Its own process group: at the timeout the whole tree goes (popup90 and the openscad or node
    # it waits for), not only GNU time, or the survivors would load the machine for later rows.
    p = subprocess.Popen(["/usr/bin/time", "-f", "POPUP90_MAXRSS_KB %M"] + cmd, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = p.communicate(timeout=timeout)
        status = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        status = "timeout"
    dt = time.monotonic() - t0
    m = re.search(r"POPUP90_MAXRSS_KB (\d+)", out)
    return dt, (int(m.group(1)) / 1024.0 if m else float("nan")), out, status


def designs():
    os.makedirs(WORK, exist_ok=True)
    out = []
    layout = os.path.join(SHARED, "data", "reference", "bunny_layout.txt")
    if os.path.exists(layout):
        d = os.path.join(WORK, "proto_bunny.popup.json")
        subprocess.run([POPUP, "import-layout", layout, "--base", "100,73.483635,44.757919", "--scale", "10", "--up", "y",
                        "--target", os.path.join(SHARED, "data", "reference", "bunny.stl"), "-o", d, "--force"],
                       check=True, capture_output=True)
        out.append(("prototype bunny (4.8k triangles, 7 components)", d))
    else:
        print(f"bench: {layout} absent: the prototype's bunny is skipped", file=sys.stderr)
    b00 = os.path.join(WORK, "bunny00.off")
    if not os.path.exists(b00):
        with tarfile.open("/usr/share/doc/libcgal-dev/data.tar.gz") as t:
            with open(b00, "wb") as f:
                f.write(t.extractfile("data/meshes/bunny00.off").read())
    out.append(("libcgal-demo bunny00 (75k triangles, 10 components)", os.path.join(ROOT, "bench", "bunny00.popup.json")))
    # Synthetic: 16 base children, each with a step in front of it: 32 components over npm's bunny.
    comps = []
    for i in range(16):
        cid = 2 * i + 1
        comps.append({"id": cid, "parent": 0, "fold": "base", "x": 2 + 6 * i, "width": 5, "height": 40 + (i % 4) * 5,
                      "depth": 15 + (i % 3) * 4})
        comps.append({"id": cid + 1, "parent": cid, "fold": "vertical", "x": 1, "width": 3, "height": 18, "depth": 5})
    syn = {"format": "popup90/1", "name": "synthetic32", "base": {"width": 100, "height": 76, "depth": 46},
           "target": {"file": os.path.join(ROOT, "examples", "bunny", "bunny.off"), "scale": 8, "up": "y",
                      "translate": [50, -5, -1]}, "components": comps}
    sp = os.path.join(WORK, "synthetic32.popup.json")
    with open(sp, "w") as f:
        json.dump(syn, f, indent=1)
    out.append(("synthetic (32 components over npm's bunny, 3.7k triangles)", sp))
    # Limits (issue 6): 500 planar components side by side, each with a step (native only: openscad's
    # CGAL backend takes hours on 500 cut-outs).
    comps = []
    for i in range(250):
        comps.append({"id": 2 * i + 1, "parent": 0, "fold": "base", "x": 5 + 10 * i, "width": 6, "height": 20, "depth": 15})
        comps.append({"id": 2 * i + 2, "parent": 2 * i + 1, "fold": "vertical", "x": 1, "width": 4, "height": 6, "depth": 4})
    many = {"format": "popup90/1", "name": "many500", "base": {"width": 2510, "height": 40, "depth": 30},
            "print": {"bed": [2600, 200, 250]}, "components": comps}
    mp = os.path.join(WORK, "many500.popup.json")
    with open(mp, "w") as f:
        json.dump(many, f, indent=1)
    out.append(("limits: 500 planar components", mp))
    # Fine targets (issue 15, item 4): simplified when read; init and one component, as a new user would.
    fine = [("fine: bunny00 Loop-refined (301,632 triangles, 1 component)", "bunny300k", ["loop", b00], ["--up", "y"]),
            ("fine: rippled torus (1,000,000 triangles, 1 component)", "torus1m", ["torus", "1000000"], [])]
    for title, name, make, init in fine:
        stl = os.path.join(WORK, name + ".stl")
        if not os.path.exists(stl):
            subprocess.run([sys.executable, os.path.join(ROOT, "bench", "fine_meshes.py")] + make + [stl], check=True)
        d = os.path.join(WORK, name + ".popup.json")
        subprocess.run([POPUP, "init", "--target", stl, "--size", "90", "-o", d, "--force"] + init, check=True,
                       capture_output=True)
        subprocess.run([POPUP, "add", d, "--on", "base"], check=True, capture_output=True)
        out.append((title, d))
    return out


# Issue 4's targets on a 2-core machine (design title prefix, engine) -> seconds.
TARGETS = {("prototype bunny", "native"): 1.0, ("prototype bunny", "wasm"): 5.0, ("prototype bunny", "openscad"): 60.0,
           ("prototype bunny", "generate"): 0.2, ("libcgal-demo bunny00", "native"): 5.0,
           ("libcgal-demo bunny00", "generate"): 1.5, ("prototype bunny", "watch update after one resize"): 0.15,
           ("fine:", "native"): 60.0}


def target_of(title, engine):
    for (prefix, e), t in TARGETS.items():
        if title.startswith(prefix) and e == engine:
            return t
    return None


def watch_updates(design, repeat, timeout):
    """Seconds `watch` reports for an update after one resize (a leaf component's width, -2 %, +2 %,
    ...): the solids of the earlier build that the edit did not change are found again."""
    wd = os.path.join(WORK, "watch")
    os.makedirs(wd, exist_ok=True)
    d = json.load(open(design))
    if "target" in d and not os.path.isabs(d["target"]["file"]):
        d["target"]["file"] = os.path.abspath(os.path.join(os.path.dirname(design), d["target"]["file"]))
    parents = {c["parent"] for c in d["components"]}
    leaf = [c for c in d["components"] if c["id"] not in parents][-1]
    path = os.path.join(wd, "w.popup.json")
    with open(path, "w") as f:
        json.dump(d, f)
    p = subprocess.Popen([POPUP, "watch", path, "-o", os.path.join(wd, "out"), "--count", str(repeat + 1),
                          "--interval", "0.05", "--force"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    times = []
    for i in range(repeat + 1):
        line = p.stdout.readline()
        while line and "wrote" not in line:
            if "constraint" in line and "hold" not in line:
                sys.exit(f"bench: watch refused the resize: {line}")
            line = p.stdout.readline()
        m = re.search(r"\(([0-9.]+) s\)", line)
        if i > 0 and m:
            times.append(float(m.group(1)))
        if i < repeat:
            w = leaf["width"] * (0.98 if i % 2 == 0 else 1.0)
            subprocess.run([POPUP, "resize", path, str(leaf["id"]), "--width", f"{w:.3f}"], check=True,
                           capture_output=True, timeout=timeout)
    p.wait(timeout=timeout)
    return statistics.median(times) if len(times) == repeat else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", default="", help="run only the designs whose title holds this text")
    a = ap.parse_args()
    rows = []
    for title, design in designs():
        if a.only not in title:
            continue
        chk = subprocess.run([POPUP, "check", design], capture_output=True, text=True)
        if chk.returncode != 0:
            sys.exit(f"bench: {design} does not pass its constraints:\n{chk.stderr}")
        name = os.path.splitext(os.path.splitext(os.path.basename(design))[0])[0]
        gen = [run([POPUP, "generate", design, "-o", os.path.join(WORK, name, "gen"), "--force"], a.timeout)
               for _ in range(a.repeat)]
        rows.append((title, "generate", statistics.median(g[0] for g in gen), max(g[1] for g in gen), "-", "ok"))
        native_only = title.startswith(("limits", "fine"))
        if not native_only:
            wt = watch_updates(design, a.repeat, a.timeout)
            rows.append((title, "watch update after one resize", wt, float("nan"), "-", "ok" if wt == wt else "failed"))
            print(f"{title:55s} watch update {wt:7.2f} s", flush=True)
        for engine in ("native",) if native_only else ("native", "wasm", "openscad"):
            reps = a.repeat if engine != "openscad" else 1
            res = []
            for _ in range(reps):
                stl = os.path.join(WORK, name, engine, name + ".stl")
                res.append(run([POPUP, "render", design, "--engine", engine, "-q", "-o", stl, "--force"], a.timeout))
            dt = statistics.median(r[0] for r in res)
            m = re.search(r"wrote .*?: (\d+) triangles", res[-1][2])
            status = "ok" if res[-1][3] == 0 else ("timeout" if res[-1][3] == "timeout" else "failed")
            rows.append((title, engine, dt, max(r[1] for r in res), m.group(1) if m else "-", status))
            print(f"{title:55s} {engine:9s} {dt:7.2f} s {rows[-1][3]:7.0f} MiB {rows[-1][4]:>7s} {status}", flush=True)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
    mem = next((l.split()[1] for l in open("/proc/meminfo") if l.startswith("MemTotal")), "?")
    path = os.path.join(ROOT, "bench", "RESULTS.md")
    lines = open(path).read().split("\n") if os.path.exists(path) else []
    # The main table: the rows under its "| design | engine |" header. With --only its other rows,
    # and the text before it, stay as they were; the sections after it always stay.
    head = next((i for i, l in enumerate(lines) if l.startswith("| design | engine |")), None)
    before, kept, after = [], [], []
    if head is not None:
        end = head + 2
        while end < len(lines) and lines[end].startswith("| "):
            end += 1
        before, kept, after = lines[:head], lines[head + 2:end], lines[end:]
    def key(line):
        cells = [c.strip() for c in line.strip("|").split("|")]
        return (cells[0], cells[1])
    new = {}
    for r in rows:
        mem_mib = "-" if r[3] != r[3] else f"{r[3]:.0f}"  # nan: killed at the timeout
        t = target_of(r[0], r[1])
        verdict = "-" if t is None else f"≤ {t:g}: {'met' if r[5] == 'ok' and r[2] <= t else 'not met'}"
        new[(r[0], r[1])] = f"| {r[0]} | {r[1]} | {r[2]:.2f} | {verdict} | {mem_mib} | {r[4]} | {r[5]} |"
    table = [new.pop(key(l), l) for l in kept] if a.only else []
    table += list(new.values())
    if not a.only or not before:
        before = ["# popup90 benchmark", "",
                  f"Machine: {os.cpu_count()} cores, {cpu}, {int(mem) // 1024 // 1024} GiB; {platform.platform()}.",
                  f"Command: `python3 bench/run.py` (median of {a.repeat} runs, openscad once; timeout {a.timeout:.0f} s).",
                  "Wall time is end to end (design in, checked, generated, rendered, validated, STL out); peak memory is",
                  "GNU time's maximum resident set of the run (popup90, or the openscad / node it waits for).", "",
                  "Target: issue 4's or 14's bound for that row (peak memory: 1024 MiB everywhere; fine targets, issue 15:",
                  "60 s and 2048 MiB). The watch row is the time watch prints for an update after one resize (a leaf's",
                  "width -2 %, +2 %, ...; load, build, write).", ""]
    with open(path, "w") as f:
        f.write("\n".join(before + ["| design | engine | wall time (s) | target (s) | peak memory (MiB) | output triangles | status |",
                                    "|---|---|---|---|---|---|---|"] + table + after))
    print("bench: wrote bench/RESULTS.md")


if __name__ == "__main__":
    main()
