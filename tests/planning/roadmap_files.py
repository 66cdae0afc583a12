#!/usr/bin/env python3
"""Independent writer of the hand-made roadmap files in tests/data/roadmaps/.

Packs the layouts documented in src/planning/roadmap.hpp / roadmap.cpp with Python's struct
module (not with the C++ writer), so that the golden reader tests in test_mmprm.cpp compare two
implementations. Both files hold the same three-node graph:

  node 0: ground (0, 0, 0), surface 0, landing      node 2: air (0.5, 0, 1)
  node 1: ground (1, 0, 0), surface 0, landing
  0 <-> 1 drive 20 J either way; every pair flies: 0->1 900, 1->0 880, 0->2 1300, 2->0 1100,
  1->2 1250, 2->1 1120 (J).

three_nodes.mnrm (version 1) predates this script; the script reproduces it byte for byte.
Run: python3 tests/planning/roadmap_files.py   (writes into tests/data/roadmaps/)
"""
import math
import os
import struct

RADIUS = 1.2
# (x, y, z, kind, surface, landing); kind 0 = ground, 1 = air.
NODES = [
    (0.0, 0.0, 0.0, 0, 0, 1),
    (1.0, 0.0, 0.0, 0, 0, 1),
    (0.5, 0.0, 1.0, 1, -1, 0),
]
INF = math.inf
# Directed edges per source node, sorted by target: (to, ground cost, air cost).
EDGES = [
    [(1, 20.0, 900.0), (2, INF, 1300.0)],
    [(0, 20.0, 880.0), (2, INF, 1250.0)],
    [(0, INF, 1100.0), (1, INF, 1120.0)],
]


def node_records() -> bytes:
    # Packed, 30 bytes each: 3 x f64 position, u8 kind, i32 surface, u8 landing.
    return b"".join(struct.pack("<dddBiB", *n) for n in NODES)


def offsets(rows) -> bytes:
    out, total = [0], 0
    for row in rows:
        total += len(row)
        out.append(total)
    return struct.pack("<%dI" % len(out), *out)


def version1() -> bytes:
    """Magic, u32 1, f64 radius, u64 nodes, u64 edges, nodes, u32 offsets x (n + 1), then
    edges (u32 to, f32 ground cost, f32 air cost; inf where a mode is invalid)."""
    n_edges = sum(len(row) for row in EDGES)
    out = b"MNRM" + struct.pack("<IdQQ", 1, RADIUS, len(NODES), n_edges) + node_records()
    out += offsets(EDGES)
    for row in EDGES:
        for to, ground, air in row:
            out += struct.pack("<Iff", to, ground, air)
    return out


def version2() -> bytes:
    """Magic, u32 2, f64 radius, u64 nodes, u64 ground edges, u64 air edges, nodes, then per
    mode (ground, then air) u32 offsets x (n + 1) and edges (u32 to, f32 cost), only the edges
    valid in that mode."""
    modes = []
    for m in (1, 2):  # index of the cost in an EDGES entry: ground, air
        modes.append([[(e[0], e[m]) for e in row if math.isfinite(e[m])] for row in EDGES])
    counts = [sum(len(row) for row in mode) for mode in modes]
    out = b"MNRM" + struct.pack("<IdQQQ", 2, RADIUS, len(NODES), *counts) + node_records()
    for mode in modes:
        out += offsets(mode)
        for row in mode:
            for to, cost in row:
                out += struct.pack("<If", to, cost)
    return out


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    data = os.path.join(here, "..", "data", "roadmaps")
    for name, content in (("three_nodes.mnrm", version1()), ("three_nodes_v2.mnrm", version2())):
        with open(os.path.join(data, name), "wb") as f:
            f.write(content)
        print("%s: %d bytes" % (name, len(content)))
