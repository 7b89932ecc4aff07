#!/usr/bin/env bash
# Tessellates a closed model at uniform level 3, then checks the stats JSON
# and the PLY file independently (python reads the binary PLY back).
set -eu
bin=$1; mesh=$2; out=$3
mkdir -p "$out"
"$bin" tessellate --mesh "$mesh" --uniform 3 --out "$out/x.ply" --stats "$out/s.json"
/usr/bin/python3 - "$out/s.json" "$out/x.ply" <<'PY'
import json, struct, sys, math, collections
s = json.load(open(sys.argv[1]))
assert s["watertight"] is True, s
assert s["boundary_edges"] == 0, s
for k in ("vertices", "triangles", "base_faces", "boundary_edges", "watertight", "tessellate_ms"):
    assert k in s, k
data = open(sys.argv[2], "rb").read()
end = data.index(b"end_header\n") + len(b"end_header\n")
header = data[:end].decode()
nv = int(header.split("element vertex ")[1].split()[0]); nf = int(header.split("element face ")[1].split()[0])
assert nv == s["vertices"] and nf == s["triangles"], (nv, nf, s)
assert "property float s" in header and "property int base_face" in header and "property double pu" in header
assert "property double pv\nproperty int pos_id\nelement face" in header
vfmt = "<dddfffffiddi"; vs = struct.calcsize(vfmt)
pos, pid, pos_of_id = [], [], {}
off = end
for i in range(nv):
    v = struct.unpack_from(vfmt, data, off); off += vs
    assert all(math.isfinite(x) for x in v), v
    assert 0 <= v[8] < s["base_faces"]
    n = math.sqrt(v[3]**2 + v[4]**2 + v[5]**2); assert abs(n - 1) < 1e-4, n
    pos.append(v[0:3])
    pid.append(v[11])
    assert 0 <= v[11] < nv, v[11]
    assert pos_of_id.setdefault(v[11], v[0:3]) == v[0:3], ("pos_id shared by two positions", i, v[11])
edges, id_edges = collections.Counter(), collections.Counter()
for t in range(nf):
    cnt, a, b, c = struct.unpack_from("<Biii", data, off); off += 13
    assert cnt == 3 and max(a, b, c) < nv
    ids = [pos[a], pos[b], pos[c]]       # weld by exact position bits
    for i in range(3):
        e = tuple(sorted((ids[i], ids[(i + 1) % 3])))
        edges[e] += 1
        id_edges[tuple(sorted((pid[[a, b, c][i]], pid[[a, b, c][(i + 1) % 3]])))] += 1
assert off == len(data), (off, len(data))
open_edges = sum(1 for e, k in edges.items() if k == 1)
assert open_edges == 0, open_edges
assert sum(1 for e, k in id_edges.items() if k == 1) == 0
assert len(pos_of_id) < nv  # Spot's UV seams duplicate vertices that pos_id welds
print("ok: %d vertices (%d positions), %d triangles, welded by position and by pos_id: 0 boundary edges"
      % (nv, len(pos_of_id), nf))
PY
