#!/usr/bin/env python3
"""Generates the hard-case suite (issue 8): small control meshes, height maps
and camera set-ups that stress topology, sharpness, precision, UVs, texture
loading and views, plus manifest.json that tells the tests what each case
must do.

    generate.py OUTDIR MODELSDIR

Only the Python standard library is used (PNG and PFM are written by hand),
so the suite is rebuilt at configure time on any machine. Every mesh is
self-checked here (face orientation of closed meshes, face counts) and the
manifest carries predictions computed from the control mesh alone, which the
C++ and CLI tests compare with what subdisp produces:

  faces         number of `f` lines (no face may be silently dropped)
  limit_faces   faces that have a limit surface (not holes; with boundary
                interpolation "none", not touching a boundary vertex)
  open_edges    control edges (v0 != v1) with exactly one limit face: a
                uniform tessellation at rate r has r * open_edges boundary
                edges, so closed inputs give 0
  self_edges    degenerate edges (a face listing one vertex twice in a
                row) of faces with a limit; see docs/hard_cases.md for how
                the tessellation treats them
  expect        "ok", or "error" with `error`, a regex the one-line message
                must match (library and CLI)
"""
import json
import math
import os
import struct
import sys
import zlib

OUT = sys.argv[1]
MODELS = sys.argv[2]


# ---------------------------------------------------------------- meshes ---
class Obj:
    def __init__(self):
        self.v = []       # (x, y, z)
        self.vt = []      # (s, t)
        self.f = []       # ([vi...], [ti...] or None), 0-based
        self.tags = []    # raw 't ...' lines
        self.holes = []
        self.boundary = "edge_and_corner"

    def vert(self, p):
        self.v.append(tuple(float(c) for c in p))
        return len(self.v) - 1

    def uv(self, t):
        self.vt.append(tuple(float(c) for c in t))
        return len(self.vt) - 1

    def face(self, vs, ts=None):
        self.f.append((list(vs), list(ts) if ts is not None else None))
        return len(self.f) - 1

    def crease(self, a, b, s):
        self.tags.append("t crease 2/1/0 %d %d %r" % (a, b, s))

    def corner(self, v, s):
        self.tags.append("t corner 1/1/0 %d %r" % (v, s))

    def hole(self, f):
        self.holes.append(f)
        self.tags.append("t hole 1/0/0 %d" % f)

    def interp(self, code):  # OpenSubdiv shape convention: 0 none, 1 edge+corner, 2 edge only
        self.boundary = {0: "none", 1: "edge_and_corner", 2: "edge_only"}[code]
        self.tags.append("t interpolateboundary 1/0/0 %d" % code)

    def transformed(self, scale=1.0, offset=(0, 0, 0)):
        o = Obj()
        o.v = [tuple(c * scale + d for c, d in zip(p, offset)) for p in self.v]
        o.vt, o.f, o.tags, o.holes, o.boundary = list(self.vt), list(self.f), list(self.tags), list(self.holes), self.boundary
        return o

    def without_uvs(self):
        o = self.transformed()
        o.vt = []
        o.f = [(vs, None) for vs, _ in self.f]
        return o

    def text(self, header):
        out = ["# " + l for l in header.splitlines()]
        out += ["v %.17g %.17g %.17g" % p for p in self.v]
        out += ["vt %.17g %.17g" % t for t in self.vt]
        for vs, ts in self.f:
            if ts is None:
                out.append("f " + " ".join(str(i + 1) for i in vs))
            else:
                out.append("f " + " ".join("%d/%d" % (i + 1, j + 1) for i, j in zip(vs, ts)))
        out += self.tags
        return "\n".join(out) + "\n"


def edge_faces(faces):
    """Edges as Far's base level builds them: one edge per vertex pair, shared
    by the faces that use it -- except that a face using the same pair again
    gets a further edge for each repeat (the k-th use joins the k-th edge of
    the pair), and every self-edge (a face listing a vertex twice in a row)
    is an edge of its own. Returns ({(a, b, k): [faces]}, [faces of each
    self-edge])."""
    e, selfs = {}, []
    for fi, vs in enumerate(faces):
        n = len(vs)
        seen = {}
        for i in range(n):
            a, b = vs[i], vs[(i + 1) % n]
            if a == b:
                selfs.append(fi)
                continue
            key = (min(a, b), max(a, b))
            k = seen.get(key, 0)
            seen[key] = k + 1
            e.setdefault(key + (k,), []).append(fi)
    return e, selfs


def predictions(faces, holes, boundary):
    """faces: list of vertex lists. Returns (limit_faces, open_edges,
    self_edges) as described at the top, from the control mesh alone."""
    ef, selfs = edge_faces(faces)
    boundary_verts = set()
    for (a, b, _), fs in ef.items():
        if len(fs) == 1:
            boundary_verts.update((a, b))
    limit = [True] * len(faces)
    for h in holes:
        limit[h] = False
    if boundary == "none":
        for fi, vs in enumerate(faces):
            if any(v in boundary_verts for v in vs):
                limit[fi] = False
    open_edges = sum(1 for fs in ef.values() if sum(limit[f] for f in fs) == 1)
    self_edges = sum(1 for f in selfs if limit[f])
    return sum(limit), open_edges, self_edges


def coincident(o, faces):
    """Two distinct vertices used by faces at exactly the same position?"""
    used = sorted(set(v for vs in faces for v in vs))
    return len(set(o.v[v] for v in used)) != len(used)


def check_closed_oriented(o, name):
    """Every directed edge of a closed, consistently oriented mesh appears once
    and its reverse once; faces' Newell normals point away from the centroid
    for star-shaped solids (checked where asked)."""
    d = {}
    for vs, _ in o.f:
        for i in range(len(vs)):
            k = (vs[i], vs[(i + 1) % len(vs)])
            d[k] = d.get(k, 0) + 1
    for (a, b), c in d.items():
        assert c == 1 and d.get((b, a)) == 1, (name, a, b)


def newell(o, vs):
    nx = ny = nz = 0.0
    for i in range(len(vs)):
        x0, y0, z0 = o.v[vs[i]]
        x1, y1, z1 = o.v[vs[(i + 1) % len(vs)]]
        nx += (y0 - y1) * (z0 + z1)
        ny += (z0 - z1) * (x0 + x1)
        nz += (x0 - x1) * (y0 + y1)
    return nx, ny, nz


def check_outward(o, name, center=(0, 0, 0)):
    for vs, _ in o.f:
        n = newell(o, vs)
        c = [sum(o.v[i][k] for i in vs) / len(vs) - center[k] for k in range(3)]
        assert sum(a * b for a, b in zip(n, c)) > 0, (name, vs)


def pole_sphere(n, rings=3, uvs=True):
    """Closed all-quad sphere whose two poles have valence n: 2n longitudes,
    each pole quad spans two longitude steps. UVs: longitude/latitude with a
    seam at longitude 0 (u = 0 | 1)."""
    o = Obj()
    m = 2 * n
    N = o.vert((0, 0, 1))
    ring = []
    for k in range(1, rings + 1):
        th = math.pi * k / (rings + 1)
        ring.append([o.vert((math.sin(th) * math.cos(2 * math.pi * j / m), math.sin(th) * math.sin(2 * math.pi * j / m),
                             math.cos(th))) for j in range(m)])
    S = o.vert((0, 0, -1))
    uvid = {}

    def t(j, k):  # UV of longitude j (0..m), ring k (0 = north pole .. rings+1)
        key = (j, k)
        if key not in uvid:
            uvid[key] = o.uv((j / m, 1 - k / (rings + 1)))
        return uvid[key]

    def pole_uv(i, k):
        key = ("p", i, k)
        if key not in uvid:
            uvid[key] = o.uv(((2 * i + 1) / m, 1 - k / (rings + 1)))
        return uvid[key]

    for i in range(n):
        j0, j1, j2 = 2 * i, 2 * i + 1, 2 * i + 2
        o.face([N, ring[0][j0], ring[0][j1], ring[0][j2 % m]], [pole_uv(i, 0), t(j0, 1), t(j1, 1), t(j2, 1)] if uvs else None)
    for k in range(rings - 1):
        for j in range(m):
            o.face([ring[k][j], ring[k + 1][j], ring[k + 1][(j + 1) % m], ring[k][(j + 1) % m]],
                   [t(j, k + 1), t(j, k + 2), t(j + 1, k + 2), t(j + 1, k + 1)] if uvs else None)
    for i in range(n):
        j0, j1, j2 = 2 * i, 2 * i + 1, 2 * i + 2
        o.face([S, ring[-1][j2 % m], ring[-1][j1], ring[-1][j0]],
               [pole_uv(i, rings + 1), t(j2, rings), t(j1, rings), t(j0, rings)] if uvs else None)
    if not uvs:
        o.vt = []
    check_closed_oriented(o, "pole%d" % n)
    check_outward(o, "pole%d" % n)
    return o


def box(sx=1.0, sy=1.0, sz=1.0, div=1, uvs=True):
    """Closed all-quad box [-sx/2, sx/2] x ... divided `div` times per side;
    each of the 6 sides is its own UV chart [0,1]^2 (all 12 box edges are UV
    seams)."""
    o = Obj()
    idx = {}

    def V(i, j, k):
        key = (i, j, k)
        if key not in idx:
            idx[key] = o.vert(((i / div - 0.5) * sx, (j / div - 0.5) * sy, (k / div - 0.5) * sz))
        return idx[key]

    # (fixed axis, value, u axis, v axis) with u x v pointing outward.
    sides = [(0, div, 1, 2), (0, 0, 2, 1), (1, div, 2, 0), (1, 0, 0, 2), (2, div, 0, 1), (2, 0, 1, 0)]
    for axis, val, ua, va in sides:
        tid = {}
        for a in range(div):
            for b in range(div):
                quad = [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)]
                vs, ts = [], []
                for (p, q) in quad:
                    c = [0, 0, 0]
                    c[axis], c[ua], c[va] = val, p, q
                    vs.append(V(*c))
                    if (p, q) not in tid:
                        tid[(p, q)] = o.uv((p / div, q / div))
                    ts.append(tid[(p, q)])
                o.face(vs, ts if uvs else None)
    if not uvs:
        o.vt = []
    check_closed_oriented(o, "box")
    return o


def grid(nx, ny, size=1.0):
    """Open all-quad plane z = 0 of nx x ny faces over [-size/2, size/2]^2, UVs [0,1]^2."""
    o = Obj()
    for j in range(ny + 1):
        for i in range(nx + 1):
            o.vert(((i / nx - 0.5) * size, (j / ny - 0.5) * size, 0))
            o.uv((i / nx, j / ny))
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            vs = [a, a + 1, a + nx + 2, a + nx + 1]
            o.face(vs, vs)
    return o


def tri_grid(nx, ny):
    """Open all-triangle plane (each grid quad split on its diagonal)."""
    q = grid(nx, ny)
    o = Obj()
    o.v, o.vt = q.v, q.vt
    for vs, _ in q.f:
        a, b, c, d = vs
        o.face([a, b, c], [a, b, c])
        o.face([a, c, d], [a, c, d])
    return o


def prism(n, uvs=True):
    """Closed prism over a regular n-gon: two n-gon caps and n side quads."""
    o = Obj()
    top = [o.vert((math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n), 0.5)) for i in range(n)]
    bot = [o.vert((math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n), -0.5)) for i in range(n)]
    cap_t = [o.uv((0.25 + 0.2 * math.cos(2 * math.pi * i / n), 0.75 + 0.2 * math.sin(2 * math.pi * i / n))) for i in range(n)]
    cap_b = [o.uv((0.75 + 0.2 * math.cos(2 * math.pi * i / n), 0.75 - 0.2 * math.sin(2 * math.pi * i / n))) for i in range(n)]
    side_t = [o.uv((i / n, 0.5)) for i in range(n + 1)]
    side_b = [o.uv((i / n, 0.0)) for i in range(n + 1)]
    o.face(top, cap_t if uvs else None)
    o.face(list(reversed(bot)), list(reversed(cap_b)) if uvs else None)
    for i in range(n):
        j = (i + 1) % n
        o.face([bot[i], bot[j], top[j], top[i]], [side_b[i], side_b[i + 1], side_t[i + 1], side_t[i]] if uvs else None)
    if not uvs:
        o.vt = []
    check_closed_oriented(o, "prism%d" % n)
    check_outward(o, "prism%d" % n)
    return o


def icosahedron():
    """Closed all-triangle icosahedron; every triangle is its own UV chart."""
    o = Obj()
    g = (1 + 5 ** 0.5) / 2
    for p in [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g), (0, -1, -g), (0, 1, -g),
              (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]:
        o.vert(tuple(c / math.sqrt(1 + g * g) for c in p))
    tris = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
            (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
            (8, 6, 7), (9, 8, 1)]
    t = [o.uv((0, 0)), o.uv((1, 0)), o.uv((0, 1))]
    for tri in tris:
        o.face(list(tri), t)
    check_closed_oriented(o, "icosahedron")
    check_outward(o, "icosahedron")
    return o


def merge(a, b, weld=None):
    """Disjoint union of two meshes; weld maps b's vertex index -> a's."""
    weld = weld or {}
    o = a.transformed()
    vmap = {}
    for i, p in enumerate(b.v):
        vmap[i] = weld[i] if i in weld else o.vert(p)
    tmap = {i: o.uv(t) for i, t in enumerate(b.vt)}
    for vs, ts in b.f:
        o.face([vmap[v] for v in vs], [tmap[t] for t in ts] if ts is not None else None)
    return o


def find_vert(o, p, eps=1e-12):
    for i, q in enumerate(o.v):
        if all(abs(x - y) <= eps for x, y in zip(p, q)):
            return i
    raise KeyError(p)


# -------------------------------------------------------------- textures ---
def png(path, w, h, channels, bits, pixel):
    """pixel(x, y) -> tuple of `channels` ints; y = 0 is the TOP row."""
    ctype = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    raw = bytearray()
    for y in range(h):
        raw.append(0)
        for x in range(w):
            for c in pixel(x, y):
                raw += struct.pack(">H", c) if bits == 16 else bytes([c])

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, ctype, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(data)
    return data


def pfm(path, w, h, channels, value):
    """value(x, y) -> tuple; y = 0 is the TOP row (PFM stores bottom row first)."""
    out = bytearray(("%s\n%d %d\n-1.0\n" % ("Pf" if channels == 1 else "PF", w, h)).encode())
    for y in reversed(range(h)):
        for x in range(w):
            for c in value(x, y):
                out += struct.pack("<f", c)
    with open(path, "wb") as f:
        f.write(bytes(out))


def bumps(x, y, w, h):
    """Smooth periodic height in [0, 1]."""
    return 0.5 + 0.25 * math.sin(2 * math.pi * x / w) + 0.25 * math.cos(4 * math.pi * y / h)


# -------------------------------------------------------------- manifest ---
cases = []
os.makedirs(os.path.join(OUT, "meshes"), exist_ok=True)
os.makedirs(os.path.join(OUT, "textures"), exist_ok=True)

BUMPS = "textures/bumps16.png"
png(os.path.join(OUT, BUMPS), 64, 64, 1, 16, lambda x, y: (int(round(65535 * bumps(x, y, 64, 64))),))


def add_mesh(name, group, what, o, scheme="catmark", expect="ok", error=None, height=None, **extra):
    """Writes meshes/NAME.obj and its manifest entry. height: None = the
    default bumps map when the mesh has UVs; a dict overrides map/scale."""
    path = "meshes/%s.obj" % name
    with open(os.path.join(OUT, path), "w") as f:
        f.write(o.text("subdisp hard case '%s' (tests/hardcases/generate.py): %s" % (name, what)))
    faces = [vs for vs, _ in o.f]
    limit, open_edges, self_edges = predictions(faces, o.holes, o.boundary)
    c = {"name": name, "group": group, "what": what, "file": path, "scheme": scheme, "faces": len(faces),
         "limit_faces": limit, "holes": len(set(o.holes)), "open_edges": open_edges, "self_edges": self_edges,
         "coincident": coincident(o, faces), "has_uv": bool(o.vt), "expect": expect}
    if error:
        c["error"] = error
    diag = 0.0
    if o.v:
        lo = [min(p[k] for p in o.v) for k in range(3)]
        hi = [max(p[k] for p in o.v) for k in range(3)]
        diag = math.sqrt(sum((b - a) ** 2 for a, b in zip(lo, hi)))
    if height is None and o.vt:
        height = {}
    if height is not None:
        h = {"map": BUMPS, "scale": 0.03 * diag, "midlevel": 0.5}
        h.update(height)
        c["height"] = h
    c.update(extra)
    cases.append(c)


# Topology ------------------------------------------------------------------
for n in (3, 5, 6, 8, 16, 64):
    add_mesh("pole%d" % n, "topology", "closed quad sphere, two extraordinary vertices of valence %d" % n, pole_sphere(n))

v2 = box()
# Split the +Z side (a, b, c, d) into two quads through a new centre vertex e:
# e is an interior vertex of valence 2.
top = next(i for i, (vs, _) in enumerate(v2.f) if all(abs(v2.v[v][2] - 0.5) < 1e-12 for v in vs))
(a, b, c, d), (ta, tb, tc, td) = v2.f[top]
e = v2.vert((0, 0, 0.5))
te = v2.uv((0.5, 0.5))
v2.f[top] = ([a, b, c, e], [ta, tb, tc, te])
v2.f.append(([a, e, c, d], [ta, te, tc, td]))
check_closed_oriented(v2, "valence2")
add_mesh("valence2_interior", "topology", "closed box with an interior vertex of valence 2", v2)

g = grid(4, 4)
add_mesh("boundary_edge_corner", "topology", "open 4x4 plane, boundary interpolation edge-and-corner", g)
ge = grid(4, 4)
ge.interp(2)
add_mesh("boundary_edge_only", "topology", "open 4x4 plane, boundary interpolation edge-only", ge)
gn = grid(4, 4)
gn.interp(0)
add_mesh("boundary_none", "topology", "open 4x4 plane, boundary interpolation none: the 12 boundary faces have no limit", gn)
gc = grid(4, 4)
gc.interp(2)
gc.corner(0, 10.0)
gc.corner(4, 2.0)
add_mesh("boundary_corners", "topology", "open 4x4 plane, edge-only boundary with corner tags 10 and 2", gc)

h1 = box(div=3)
mid = next(i for i, (vs, _) in enumerate(h1.f) if all(abs(h1.v[v][2] - 0.5) < 1e-12 for v in vs)
           and all(abs(h1.v[v][0]) < 0.5 - 1e-9 and abs(h1.v[v][1]) < 0.5 - 1e-9 for v in vs))
h1.hole(mid)
add_mesh("hole_middle", "topology", "3x3x3 box with a hole tag on the middle face of one side", h1)
h2 = box(div=3)
corner_faces = [i for i, (vs, _) in enumerate(h2.f) if any(all(abs(abs(c) - 0.5) < 1e-12 for c in h2.v[v]) for v in vs)]
h2.hole(corner_faces[0])
h2.hole(corner_faces[1])
h2.hole(corner_faces[1])  # tagged twice: still one hole
add_mesh("holes_at_corner", "topology", "3x3x3 box with holes on two faces at a valence-3 corner (one tagged twice)", h2)

for n in (5, 7, 10, 16):
    add_mesh("ngon%d_prism" % n, "topology", "closed prism with two %d-sided faces" % n, prism(n))
single = Obj()
for i in range(12):
    single.vert((math.cos(2 * math.pi * i / 12), math.sin(2 * math.pi * i / 12), 0))
    single.uv((0.5 + 0.5 * math.cos(2 * math.pi * i / 12), 0.5 + 0.5 * math.sin(2 * math.pi * i / 12)))
single.face(list(range(12)), list(range(12)))
add_mesh("ngon12_single", "topology", "one isolated 12-sided face (open)", single)

add_mesh("tris_catmark", "topology", "closed all-triangle icosahedron, Catmull-Clark", icosahedron())
add_mesh("tris_loop", "topology", "closed all-triangle icosahedron, Loop", icosahedron(), scheme="loop")
add_mesh("tris_loop_open", "topology", "open all-triangle 4x4 plane, Loop", tri_grid(4, 4), scheme="loop")
add_mesh("loop_with_quad", "topology", "a quad in a Loop mesh", grid(1, 1), scheme="loop", expect="error",
         error=r"loop_with_quad\.obj:\d+: face has 4 vertices; the Loop scheme needs an all-triangle mesh")

fin = box()
tv = [v for v in range(len(fin.v)) if abs(fin.v[v][2] - 0.5) < 1e-12 and abs(fin.v[v][1] - 0.5) < 1e-12]
p0, p1 = sorted(tv, key=lambda v: fin.v[v][0])
f2 = fin.vert((fin.v[p1][0], 0.5, 1.5))
f3 = fin.vert((fin.v[p0][0], 0.5, 1.5))
t = [fin.uv(x) for x in ((0, 0), (1, 0), (1, 1), (0, 1))]
fin.face([p0, p1, f2, f3], t)
add_mesh("nonmanifold_fin", "topology", "closed box with a fin: one edge shared by 3 faces", fin)

b = box()
cube2 = box().transformed(offset=(1, 1, 0))
# Weld cube2's edge x = y = -0.5 + 1 onto b's edge x = y = 0.5.
weld = {i: find_vert(b, p) for i, p in enumerate(cube2.v)
        if any(all(abs(x - y) < 1e-12 for x, y in zip(p, q)) for q in b.v)}
edge4 = merge(b, cube2, weld)
assert len(weld) == 2
add_mesh("nonmanifold_edge4", "topology", "two boxes sharing one edge: 4 faces on that edge", edge4)

cube3 = box().transformed(offset=(1, 1, 1))
weld = {i: find_vert(b, p) for i, p in enumerate(cube3.v)
        if any(all(abs(x - y) < 1e-12 for x, y in zip(p, q)) for q in b.v)}
assert len(weld) == 1
bow = merge(b, cube3, weld)
add_mesh("bowtie_boxes", "topology", "two closed boxes sharing one vertex (non-manifold vertex)", bow)
bp = Obj()
for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 0, 0), (-1, -1, 0), (0, -1, 0)]:
    bp.vert(p)
    bp.uv(p[:2])
bp.face([0, 1, 2, 3], [0, 1, 2, 3])
bp.face([0, 4, 5, 6], [0, 4, 5, 6])
add_mesh("bowtie_quads", "topology", "two open quads sharing one vertex", bp)

flip = box()
vs, ts = flip.f[0]
flip.f[0] = (list(reversed(vs)), list(reversed(ts)))
add_mesh("flipped_face", "topology", "box with one face wound the other way (4 inconsistently oriented edges)", flip)

iso = box()
for p in [(0, 0, 0), (0.2, 0.1, 0.3), (0.4, -0.4, 0.4)]:
    iso.vert(p)
add_mesh("isolated_vertices", "topology", "closed box plus 3 vertices used by no face", iso)

tet = Obj()
for p in [(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)]:
    tet.vert(p)
for tri in [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)]:
    tet.face([tri[0], tri[1], tri[1], tri[2]])
add_mesh("repeated_vertex", "topology", "closed tetrahedron whose faces are quads with a repeated vertex (f a b b c)", tet)

za = box()
for i, p in enumerate(za.v):
    if abs(p[2] - 0.5) < 1e-12:
        za.v[i] = (0.0, 0.0, 0.5)  # the whole +Z side collapses to a point
add_mesh("zero_area_face", "topology", "closed box whose +Z side collapses to one point (zero area, 4 distinct vertices)", za)
flat = box(sz=0.0)
add_mesh("zero_area_box", "topology", "closed box of zero height: side faces have zero area", flat)
add_mesh("sliver_box", "topology", "closed box 1 x 1e-6 x 1: side faces of aspect 1e6", box(sy=1e-6))
fan = Obj()
fan.vert((0, 0, 0))
fan.uv((0, 0))
for i in range(5):
    a = i * 1e-6
    fan.vert((math.cos(a), math.sin(a), 0))
    fan.uv((1, i / 4))
for i in range(4):
    fan.face([0, i + 1, i + 2], [0, i + 1, i + 2])
add_mesh("sliver_fan", "topology", "open fan of 4 triangles of aspect 1e6 (angle 1e-6)", fan)

# Sharpness -----------------------------------------------------------------
for s, tag in ((0.3, "0_3"), (1.5, "1_5"), (10.0, "10")):
    cb = box()
    top = [v for v in range(len(cb.v)) if abs(cb.v[v][2] - 0.5) < 1e-12]
    ring = sorted(top, key=lambda v: math.atan2(cb.v[v][1], cb.v[v][0]))
    for i in range(4):
        cb.crease(ring[i], ring[(i + 1) % 4], s)
    add_mesh("crease_%s" % tag, "sharpness", "box with a crease of sharpness %g around the +Z side" % s, cb)
hs = box()
hs.crease(0, 1, 1e300)
hs.corner(2, 1e39)
add_mesh("sharpness_1e300", "sharpness", "crease 1e300 and corner 1e39 (beyond float): infinitely sharp", hs)
cc = box()
for v in range(len(cc.v)):
    p = cc.v[v]
    if p == (0.5, 0.5, 0.5):
        cc.corner(v, 10.0)
    if p == (-0.5, -0.5, -0.5):
        cc.corner(v, 2.0)
add_mesh("corners", "sharpness", "box with corner tags of sharpness 10 and 2", cc)


def meridian(o, n, j, rings):
    """Vertices from the north pole down longitude j of pole_sphere(n)."""
    return [0] + [1 + k * 2 * n + j for k in range(rings)] + [len(o.v) - 1]


ps5 = pole_sphere(5)
for j in (0, 4, 6):
    m = meridian(ps5, 5, j, 3)
    for a, bb in zip(m, m[1:]):
        ps5.crease(a, bb, 10.0)
add_mesh("crease_chains_pole5", "sharpness", "three infinitely sharp crease chains meeting at both valence-5 poles", ps5)
ps6 = pole_sphere(6)
m = meridian(ps6, 6, 0, 3) + meridian(ps6, 6, 6, 3)[::-1][1:]
for i, (a, bb) in enumerate(zip(m, m[1:])):
    ps6.crease(a, bb, (0.3, 1.5, 10.0)[i % 3])
add_mesh("crease_loop_pole6_semi", "sharpness",
         "crease loop through both valence-6 poles with sharpness cycling 0.3, 1.5, 10", ps6)
dart = pole_sphere(5)
m = meridian(dart, 5, 2, 3)
dart.crease(m[0], m[1], 10.0)
dart.crease(m[1], m[2], 10.0)
add_mesh("dart_pole5", "sharpness", "sharp crease chain ending inside the surface (dart) at a valence-5 pole", dart)

# Scale and precision ---------------------------------------------------------
base = pole_sphere(5)
# (Height scales follow the size: 3% of the diagonal, as for every case.)
add_mesh("scale_1e-6", "precision", "the pole5 sphere scaled by 1e-6", base.transformed(scale=1e-6))
add_mesh("scale_1e6", "precision", "the pole5 sphere scaled by 1e6", base.transformed(scale=1e6))
add_mesh("offset_1e6", "precision", "the pole5 sphere moved 1e6 from the origin along (1, 1, 1)",
         base.transformed(offset=(1e6, 1e6, 1e6)))
add_mesh("offset_1e6_scale_1e-3", "precision", "the pole5 sphere scaled 1e-3, 1e6 from the origin",
         base.transformed(scale=1e-3, offset=(1e6, 0, 0)))
add_mesh("height_scale_0", "precision", "pole5 sphere, height map with scale 0 (no displacement)", base, height={"scale": 0.0})
add_mesh("height_scale_huge", "precision", "pole5 sphere, height scale 1e4 (5000x the model size)", base,
         height={"scale": 1e4})

# UVs ---------------------------------------------------------------------------
zu = box()
zu.vt = [(0.5, 0.5)]
zu.f = [(vs, [0] * len(vs)) for vs, _ in zu.f]
add_mesh("uv_zero_area", "uv", "box whose UVs are all (0.5, 0.5): zero-area UV faces everywhere", zu)
zf = box()
zf.f[2] = (zf.f[2][0], [zf.uv((0.3, 0.3))] * 4)
add_mesh("uv_zero_area_face", "uv", "box with one face whose 4 UVs coincide", zf)
mir = pole_sphere(4)
mir.vt = [(1 - abs(2 * s - 1), t) for s, t in mir.vt]
add_mesh("uv_mirrored", "uv", "pole4 sphere with u mirrored on one half (u = 1 - abs(2s - 1))", mir)
add_mesh("uv_seams", "uv", "3x3x3 box, every side its own UV chart (seams on all 12 box edges)", box(div=3))
out = pole_sphere(5)
out.vt = [(10 * s - 3.7, 7 * t + 2.2) for s, t in out.vt]
add_mesh("uv_outside_unit", "uv", "pole5 sphere with UVs in [-3.7, 6.3] x [2.2, 9.2]", out)
nouv = pole_sphere(5, uvs=False)
add_mesh("uv_missing", "uv", "pole5 sphere without vt lines (tessellates; with a height map: error)", nouv,
         height={}, height_error=r"uv_missing\.obj: mesh has no texture coordinates \(vt\), so the height map .*bumps16\.png cannot be applied")

# Regression shapes from OpenSubdiv --------------------------------------------------
def parse_obj(path):
    o = Obj()
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            o.v.append(tuple(map(float, w[1:4])))
        elif w[0] == "vt":
            o.vt.append(tuple(map(float, w[1:3])))
        elif w[0] == "f":
            o.f.append(([int(x.split("/")[0]) - 1 for x in w[1:]], None))
        elif w[0] == "t" and w[1] == "hole":
            ni = int(w[2].split("/")[0])
            o.holes += [int(x) for x in w[3:3 + ni]]
        elif w[0] == "t" and w[1] == "interpolateboundary":
            o.boundary = {0: "none", 1: "edge_and_corner", 2: "edge_only"}[int(w[3])]
    return o


for fn in sorted(os.listdir(os.path.join(MODELS, "opensubdiv"))):
    if not fn.endswith(".obj"):
        continue
    o = parse_obj(os.path.join(MODELS, "opensubdiv", fn))
    faces = [vs for vs, _ in o.f]
    limit, open_edges, self_edges = predictions(faces, o.holes, o.boundary)
    c = {"name": fn[:-4], "group": "regression", "what": "OpenSubdiv regression shape models/opensubdiv/" + fn,
         "file": os.path.join(MODELS, "opensubdiv", fn), "scheme": "catmark", "faces": len(faces), "limit_faces": limit,
         "holes": len(set(o.holes)), "open_edges": open_edges, "self_edges": self_edges,
         "coincident": coincident(o, faces), "has_uv": bool(o.vt), "expect": "ok"}
    if o.vt:
        c["height"] = {"map": BUMPS, "scale": 0.02, "midlevel": 0.5}
    if fn == "catmark_val2_interior.obj":
        # OpenSubdiv 3.5.0's Bfr reads uninitialised memory building the
        # surfaces of faces 48 and 49 (lines 292-293: valence-2 vertices, a
        # boundary and sharpness-5 creases; fixed upstream by OpenSubdiv PR
        # 1301) and crashed in about half of the runs: Subdivision::create()
        # rejects the configuration with one line. The same mesh without
        # those creases (below) is evaluated everywhere.
        c.update(expect="error", stage="subdivision",
                 error=r"catmark_val2_interior\.obj: faces 48, 49: a valence-2 interior vertex next to a boundary "
                       r"and a crease, which OpenSubdiv 3\.5\.0's Bfr cannot evaluate")
        cases.append(c)
        src = os.path.join(MODELS, "opensubdiv", fn)
        dst = os.path.join(OUT, "meshes", "val2_interior_uncreased.obj")
        with open(src) as fi, open(dst, "w") as fo:
            for line in fi:
                w = line.split()
                if len(w) == 6 and w[:2] == ["t", "crease"] and float(w[5]) == 5.0:
                    continue
                fo.write(line)
        o = parse_obj(dst)
        faces = [vs for vs, _ in o.f]
        limit, open_edges, self_edges = predictions(faces, o.holes, o.boundary)
        c = dict(c, name="val2_interior_uncreased", file="meshes/val2_interior_uncreased.obj", expect="ok", limit_faces=limit, open_edges=open_edges,
                 self_edges=self_edges, coincident=coincident(o, faces),
                 what="catmark_val2_interior without its three sharpness-5 creases (faces 48 and 49 evaluable)")
        del c["error"], c["stage"]
    cases.append(c)

# Textures (applied to the pole5 sphere) ---------------------------------------------
tex = []


def add_tex(name, what, path, expect="ok", error=None, **extra):
    t = {"name": name, "what": what, "file": path, "expect": expect}
    if error:
        t["error"] = error
    t.update(extra)
    tex.append(t)


T = os.path.join(OUT, "textures")
pfm(os.path.join(T, "nan.pfm"), 4, 4, 1, lambda x, y: (float("nan") if (x, y) == (1, 2) else 0.5,))
add_tex("tex_nan", "4x4 float PFM with a NaN texel at (1, 2)", "textures/nan.pfm", "error",
        r"nan\.pfm: texel \(1, 2\) channel 0 is NaN \(x from the left, y from the top\)")
pfm(os.path.join(T, "inf.pfm"), 4, 4, 3, lambda x, y: (0.1, float("inf") if (x, y) == (3, 0) else 0.2, 0.3))
add_tex("tex_inf", "4x4 RGB float PFM with +Inf in channel 1 of texel (3, 0)", "textures/inf.pfm", "error",
        r"inf\.pfm: texel \(3, 0\) channel 1 is infinite")
png(os.path.join(T, "one_by_one.png"), 1, 1, 1, 8, lambda x, y: (200,))
add_tex("tex_1x1", "1x1 8-bit grey PNG (value 200)", "textures/one_by_one.png", width=1, height=1, channels=1, bits=8,
        min=200 / 255, max=200 / 255)
png(os.path.join(T, "wide_1000x3.png"), 1000, 3, 1, 8, lambda x, y: ((x * 255) // 999,))
add_tex("tex_1000x3", "1000x3 8-bit grey PNG, horizontal ramp 0..255", "textures/wide_1000x3.png", width=1000, height=3,
        channels=1, bits=8, min=0.0, max=1.0)
png(os.path.join(T, "ramp16.png"), 16, 16, 1, 16, lambda x, y: (x * 4096 + y,))
add_tex("tex_16bit", "16x16 16-bit grey PNG, values x*4096 + y (top row y = 0)", "textures/ramp16.png", width=16,
        height=16, channels=1, bits=16, min=0.0, max=(15 * 4096 + 15) / 65535)
pfm(os.path.join(T, "float_rgb.pfm"), 8, 8, 3, lambda x, y: (x * 1.5, 0.0, 0.0))
add_tex("tex_float", "8x8 RGB float PFM, red = 1.5 x (beyond 1), height = Rec.709 luminance", "textures/float_rgb.pfm",
        width=8, height=8, channels=3, bits=32, min=0.0, max=0.2126 * 10.5)
png(os.path.join(T, "grey_alpha.png"), 4, 4, 2, 8, lambda x, y: (x * 85, 255 - x * 85))
add_tex("tex_2_channels", "4x4 grey+alpha PNG (alpha 255 - grey): height = channel 0 as stored, not premultiplied",
        "textures/grey_alpha.png", width=4, height=4, channels=2, bits=8, min=0.0, max=1.0)
png(os.path.join(T, "rgba.png"), 4, 4, 4, 8, lambda x, y: (255, 0, 0, 17))
add_tex("tex_4_channels", "4x4 RGBA PNG, pure red, alpha 17: height = Rec.709 luminance 0.2126 (alpha ignored)",
        "textures/rgba.png", width=4, height=4, channels=4, bits=8, min=0.2126, max=0.2126)
good = png(os.path.join(T, "good64.png"), 64, 64, 1, 8, lambda x, y: (int(255 * bumps(x, y, 64, 64)),))
with open(os.path.join(T, "truncated.png"), "wb") as f:
    f.write(good[: len(good) * 6 // 10])
add_tex("tex_truncated", "the first 60% of a valid 64x64 PNG", "textures/truncated.png", "error",
        r"truncated\.png: cannot (read|decode) image")
with open(os.path.join(T, "corrupt.png"), "wb") as f:
    f.write(good[:33] + bytes((i * 37 + 11) % 256 for i in range(400)))
add_tex("tex_corrupt", "valid PNG header followed by garbage", "textures/corrupt.png", "error",
        r"corrupt\.png: cannot (read|decode) image")
open(os.path.join(T, "empty.png"), "wb").close()
add_tex("tex_empty", "zero-byte file named .png", "textures/empty.png", "error", r"empty\.png: cannot read image")
with open(os.path.join(T, "text.png"), "w") as f:
    f.write("v 0 0 0\nthis is not an image\n")
add_tex("tex_text", "a text file named .png", "textures/text.png", "error", r"text\.png: cannot read image")
add_tex("tex_missing", "a path that does not exist", "textures/nope.png", "error", r"nope\.png: no such file")

# Views (the pole5 sphere unless said otherwise; positions in object units) ---------------------------
views = [
    {"name": "view_inside", "what": "eye at the centre of the closed sphere", "eye": [0, 0, 0], "target": [0, 0, -1]},
    {"name": "view_on_surface", "what": "eye on the control cage (north pole), looking down through the model",
     "eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 1, 0]},
    {"name": "view_grazing", "what": "plane seen from 1e-3 above, along its surface", "mesh": "boundary_edge_corner",
     "eye": [0, -3, 1e-3], "target": [0, 0, 1e-3], "up": [0, 0, 1]},
    {"name": "view_edge_on", "what": "plane seen exactly edge-on (eye in its plane)", "mesh": "boundary_edge_corner",
     "eye": [0, -3, 0], "target": [0, 0, 0], "up": [0, 0, 1]},
    {"name": "view_looking_away", "what": "target behind: the model is entirely behind the eye", "eye": [0, 0, 5],
     "target": [0, 0, 10]},
    {"name": "view_far", "what": "model 1e5 diagonals away (sub-pixel)", "eye": [0, 0, 2e5], "target": [0, 0, 0]},
    {"name": "view_eye_is_target", "what": "eye = target", "eye": [1, 2, 3], "target": [1, 2, 3], "expect": "error",
     "error": r"camera: eye \(1,2,3\) and target \(1,2,3\) coincide"},
    {"name": "view_up_parallel", "what": "up parallel to the view direction", "eye": [0, 0, 5], "target": [0, 0, 0],
     "up": [0, 0, 2], "expect": "error", "error": r"camera: up \(0,0,2\) is parallel to the view direction"},
    {"name": "view_up_zero", "what": "up = 0", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 0, 0],
     "expect": "error", "error": r"camera: up vector is zero"},
    {"name": "view_fov_0", "what": "field of view 0", "eye": [0, 0, 5], "target": [0, 0, 0], "fov": 0,
     "expect": "error", "error": r"(camera: field of view|--fov) 0(\.0+)? is outside \(0, 180\) degrees"},
    {"name": "view_fov_180", "what": "field of view 180", "eye": [0, 0, 5], "target": [0, 0, 0], "fov": 180,
     "expect": "error", "error": r"(camera: field of view|--fov) 180(\.0+)? is outside \(0, 180\) degrees"},
    {"name": "view_fov_tiny", "what": "field of view 1e-4 degrees", "eye": [0, 0, 5], "target": [0, 0, 0],
     "fov": 1e-4, "expect": "error", "error": r"(camera: field of view|--fov) 0\.0001\d* is degenerate \(use 0\.001\.\.179 degrees\)"},
]
for v in views:
    v.setdefault("mesh", "pole5")
    v.setdefault("up", [0, 1, 0])
    v.setdefault("fov", 40)
    v.setdefault("expect", "ok")

manifest = {"generator": "tests/hardcases/generate.py", "height_map": BUMPS, "meshes": cases, "textures": tex,
            "views": views}
with open(os.path.join(OUT, "manifest.json"), "w") as f:
    json.dump(manifest, f, indent=1, sort_keys=True)
with open(os.path.join(OUT, "cases.txt"), "w") as f:
    for c in cases:
        f.write("mesh %s%s\n" % (c["name"], " disabled" if "disabled" in c else ""))
    for t in tex:
        f.write("texture %s\n" % t["name"])
    for v in views:
        f.write("view %s\n" % v["name"])
