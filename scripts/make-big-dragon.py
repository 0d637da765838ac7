#!/usr/bin/env python3
"""A big mesh for the scale figures: the npm dragon (assets/dragon_vrip.ply.gz, 871,414
triangles) with every triangle split in four at its edge midpoints, LEVELS times (default 2:
13,942,624 triangles), written as a binary little-endian PLY (float x y z; uchar-count int
vertex_indices, the dragon's own layout). The surface stays the same (midpoints lie on the flat
triangles), so octrees of the big mesh equal those of the dragon at the same resolution up to
rounding of the new vertices: the build's and the loader's cost grow, not the picture. Not
committed (about 290 MB); BENCHMARKS.md, "Big meshes".

  python3 scripts/make-big-dragon.py [--levels 2] [--in assets/dragon_vrip.ply.gz] OUT.ply
"""
import argparse
import gzip
import sys
import time

import numpy as np


def read_ascii_ply(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rb") as f:
        n_vertex = n_face = None
        while True:
            line = f.readline()
            if not line:
                sys.exit(f"{path}: no end_header")
            words = line.split()
            if words[:2] == [b"format", b"binary_little_endian"] or words[:2] == [b"format", b"binary_big_endian"]:
                sys.exit(f"{path}: expected the npm dragon's ASCII PLY")
            if words[:2] == [b"element", b"vertex"]:
                n_vertex = int(words[2])
            if words[:2] == [b"element", b"face"]:
                n_face = int(words[2])
            if words == [b"end_header"]:
                break
        body = f.read()
    values = np.array(body.split(), dtype=np.float64)
    v = values[: 3 * n_vertex].reshape(n_vertex, 3).astype(np.float32)
    faces = values[3 * n_vertex :].reshape(n_face, 4).astype(np.int64)
    if not np.all(faces[:, 0] == 3):
        sys.exit(f"{path}: not all faces are triangles")
    return v, faces[:, 1:4]


def subdivide(v, t):
    """Each triangle (a, b, c) into four with the midpoints ab, bc, ca, shared between the two
    triangles of an edge."""
    edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])  # 3F x 2, per corner
    key = np.sort(edges, axis=1)
    key64 = key[:, 0] * np.int64(len(v)) + key[:, 1]
    unique, inverse = np.unique(key64, return_inverse=True)
    a = unique // len(v)
    b = unique % len(v)
    mid = ((v[a].astype(np.float64) + v[b].astype(np.float64)) * 0.5).astype(np.float32)
    m = inverse.reshape(3, len(t)).T + len(v)  # midpoint index of edge ab, bc, ca per triangle
    v2 = np.concatenate([v, mid])
    t0, t1, t2 = t[:, 0], t[:, 1], t[:, 2]
    ab, bc, ca = m[:, 0], m[:, 1], m[:, 2]
    t2_ = np.concatenate(
        [
            np.stack([t0, ab, ca], axis=1),
            np.stack([ab, t1, bc], axis=1),
            np.stack([ca, bc, t2], axis=1),
            np.stack([ab, bc, ca], axis=1),
        ]
    )
    return v2, t2_


def write_binary_ply(path, v, t):
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        "comment the npm dragon subdivided by scripts/make-big-dragon.py\n"
        f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(t)}\nproperty list uchar int vertex_indices\nend_header\n"
    ).encode()
    face = np.empty(len(t), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    face["n"] = 3
    face["i"] = t.astype(np.int32)
    with open(path, "wb") as f:
        f.write(header)
        f.write(v.astype("<f4").tobytes())
        f.write(face.tobytes())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--in", dest="src", default="assets/dragon_vrip.ply.gz")
    ap.add_argument("--levels", type=int, default=2)
    a = ap.parse_args()
    t0 = time.time()
    v, t = read_ascii_ply(a.src)
    print(f"read {a.src}: {len(v)} vertices, {len(t)} triangles ({time.time() - t0:.1f} s)")
    for level in range(a.levels):
        v, t = subdivide(v, t)
        print(f"level {level + 1}: {len(v)} vertices, {len(t)} triangles ({time.time() - t0:.1f} s)")
    write_binary_ply(a.out, v, t)
    print(f"wrote {a.out} ({time.time() - t0:.1f} s)")


if __name__ == "__main__":
    main()
