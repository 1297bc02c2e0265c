#!/usr/bin/env python3
"""Fine target meshes for the benchmark's 300k and 1M rows (issue 15, item 4).

  fine_meshes.py loop IN.off OUT.stl      one Loop subdivision step (4x the faces, smooth)
  fine_meshes.py torus N OUT.stl          a torus with scan-like ripples, exactly N triangles
                                          (N = 2 * u * v with u = 2 v), 90 mm across

Binary STL out; deterministic (no randomness), so a row measures the same mesh every time.
"""
import math
import struct
import sys


def read_off(path):
    words = []
    with open(path) as f:
        for line in f:
            line = line.split('#')[0]
            words += line.split()
    assert words[0] == 'OFF', path + ': not an OFF file'
    nv, nf = int(words[1]), int(words[2])
    at = 4
    pts = []
    for _ in range(nv):
        pts.append(tuple(float(w) for w in words[at:at + 3]))
        at += 3
    faces = []
    for _ in range(nf):
        n = int(words[at])
        idx = [int(w) for w in words[at + 1:at + 1 + n]]
        at += 1 + n
        for k in range(1, n - 1):  # fan
            faces.append((idx[0], idx[k], idx[k + 1]))
    return pts, faces


def loop(pts, faces):
    """One step of Loop subdivision (Warren's weights) on a closed triangle mesh."""
    edge_opp = {}
    nbrs = [set() for _ in pts]
    for a, b, c in faces:
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            edge_opp.setdefault((min(u, v), max(u, v)), []).append(w)
            nbrs[u].add(v)
            nbrs[v].add(u)
    new = []
    for i, p in enumerate(pts):
        n = len(nbrs[i])
        beta = 3.0 / 16 if n == 3 else 3.0 / (8 * n)
        s = [sum(pts[j][k] for j in nbrs[i]) for k in range(3)]
        new.append(tuple((1 - n * beta) * p[k] + beta * s[k] for k in range(3)))
    mid = {}
    for (u, v), opp in edge_opp.items():
        if len(opp) == 2:
            q = tuple(3 / 8 * (pts[u][k] + pts[v][k]) + 1 / 8 * (pts[opp[0]][k] + pts[opp[1]][k]) for k in range(3))
        else:  # a border edge: its midpoint
            q = tuple((pts[u][k] + pts[v][k]) / 2 for k in range(3))
        mid[(u, v)] = len(new)
        new.append(q)
    out = []
    for a, b, c in faces:
        ab, bc, ca = (mid[(min(x, y), max(x, y))] for x, y in ((a, b), (b, c), (c, a)))
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return new, out


def torus(n):
    """A torus (radii 30 and 15 mm) with ripples 0.03 mm high, 2 mm apart: n = 2 u v, u = 2 v."""
    v = int(round(math.sqrt(n / 4)))
    u = 2 * v
    assert 2 * u * v == n, 'N must be 4 v^2 for an integer v (e.g. 1000000, 300304)'
    pts = []
    for i in range(u):
        a = 2 * math.pi * i / u
        for j in range(v):
            b = 2 * math.pi * j / v
            r = 15 + 0.03 * math.sin(47 * a) * math.sin(23 * b)
            pts.append(((30 + r * math.cos(b)) * math.cos(a), (30 + r * math.cos(b)) * math.sin(a), r * math.sin(b)))
    faces = []
    for i in range(u):
        for j in range(v):
            p, q = i * v + j, ((i + 1) % u) * v + j
            p1, q1 = i * v + (j + 1) % v, ((i + 1) % u) * v + (j + 1) % v
            faces += [(p, q, q1), (p, q1, p1)]
    return pts, faces


def write_stl(path, pts, faces):
    with open(path, 'wb') as f:
        f.write(b'popup90 bench fine mesh'.ljust(80, b' '))
        f.write(struct.pack('<I', len(faces)))
        pack = struct.Struct('<12fH').pack
        for a, b, c in faces:
            f.write(pack(0, 0, 0, *pts[a], *pts[b], *pts[c], 0))


if __name__ == '__main__':
    if len(sys.argv) != 4 or sys.argv[1] not in ('loop', 'torus'):
        sys.exit(__doc__)
    if sys.argv[1] == 'loop':
        mesh = loop(*read_off(sys.argv[2]))
    else:
        mesh = torus(int(sys.argv[2]))
    write_stl(sys.argv[3], *mesh)
