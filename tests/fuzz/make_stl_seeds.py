#!/usr/bin/env python3
"""Writes the STL seed files of tests/fuzz/corpus/stl/ (valid, broken and boundary inputs).

Run from anywhere: /usr/bin/python3 tests/fuzz/make_stl_seeds.py. Existing seeds with other
names (regressions found by the fuzzers) are left alone.
"""
import math
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "stl")

# A tetrahedron: four outward triangles over four corners (millimetres).
CORNERS = [(0, 0, 0), (10, 0, 0), (0, 10, 0), (0, 0, 10)]
FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / length for x in n]


def triangles(faces=FACES, corners=CORNERS):
    return [[corners[i] for i in f] for f in faces]


def ascii_stl(tris, name="tet", keyword_case=str.lower, eol="\n", end=True, normals=None):
    k = keyword_case
    lines = [f"{k('solid')} {name}"]
    for t, tri in enumerate(tris):
        n = normals[t] if normals else normal(*tri)
        lines.append(f"  {k('facet normal')} {n[0]} {n[1]} {n[2]}")
        lines.append(f"    {k('outer loop')}")
        for p in tri:
            lines.append(f"      {k('vertex')} {p[0]} {p[1]} {p[2]}")
        lines.append(f"    {k('endloop')}")
        lines.append(f"  {k('endfacet')}")
    if end:
        lines.append(f"{k('endsolid')} {name}")
    return (eol.join(lines) + eol).encode()


def binary_stl(tris, header=b"millsim fuzz seed", count=None, normals=None):
    out = header.ljust(80, b"\0")[:80]
    out += struct.pack("<I", len(tris) if count is None else count)
    for t, tri in enumerate(tris):
        n = normals[t] if normals else normal(*tri)
        out += struct.pack("<3f", *n)
        for p in tri:
            out += struct.pack("<3f", *p)
        out += b"\0\0"
    return out


def write(name, data):
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)


def main():
    os.makedirs(OUT, exist_ok=True)
    tet = triangles()
    write("ascii_tet.stl", ascii_stl(tet))
    write("binary_tet.stl", binary_stl(tet))
    write("binary_solid_header.stl", binary_stl(tet, header=b"solid looks like ascii"))
    write("ascii_upper_crlf.stl", ascii_stl(tet, keyword_case=str.upper, eol="\r\n"))
    write("ascii_bom_no_endsolid.stl", b"\xef\xbb\xbf" + ascii_stl(tet, end=False))
    write("ascii_two_solids.stl", ascii_stl(tet[:2], name="a") + ascii_stl(tet[2:], name="b"))
    write("ascii_nan_normals.stl", ascii_stl(tet, normals=[[float("nan")] * 3] * 4))
    write("ascii_truncated.stl", ascii_stl(tet)[:150])
    write("ascii_quad.stl", ascii_stl(tet).replace(b"    endloop", b"      vertex 1 1 1\n    endloop", 1))
    write("ascii_inf_vertex.stl", ascii_stl(tet).replace(b"vertex 10 0 0", b"vertex inf 0 0", 1))
    write("ascii_bad_number.stl", ascii_stl(tet).replace(b"vertex 0 10 0", b"vertex 0 1O 0", 1))
    write("ascii_huge_exponent.stl", ascii_stl(tet).replace(b"vertex 0 0 10", b"vertex 0 0 1e309", 1))
    write("ascii_empty_solid.stl", b"solid empty\nendsolid empty\n")
    write("ascii_solid_only.stl", b"solid")
    write("binary_truncated.stl", binary_stl(tet)[:-17])
    write("binary_trailing_bytes.stl", binary_stl(tet) + b"\0" * 7)
    write("binary_count_zero.stl", binary_stl([], count=0))
    # A header claiming 2^32 - 1 triangles: must be refused from the size before allocating.
    write("binary_count_4e9.stl", binary_stl([], count=0xFFFFFFFF))
    write("binary_count_4e9_with_data.stl", binary_stl(tet, count=0xFFFFFFFF))
    write("binary_count_over_limit.stl", binary_stl([], count=50_000_001))
    write("binary_short.stl", binary_stl(tet)[:83])
    degenerate = [[(0, 0, 0), (1, 1, 1), (2, 2, 2)], [(5, 5, 5)] * 3] + tet
    write("binary_degenerate.stl", binary_stl(degenerate))
    write("binary_all_degenerate.stl", binary_stl([[(1, 2, 3)] * 3] * 2))
    big = 3.0e38  # near FLT_MAX: the weld grid must refuse, not overflow
    write("binary_huge_coordinates.stl",
          binary_stl([[(big, 0, 0), (-big, big, 0), (0, -big, big)]]))
    write("binary_nan_vertex.stl",
          binary_stl(tet)[:84 + 12] + struct.pack("<f", float("nan")) + binary_stl(tet)[84 + 16:])
    write("binary_denormal.stl", binary_stl([[(1e-45, 0, 0), (0, 1e-45, 0), (0, 0, 1e-45)]]))


if __name__ == "__main__":
    main()
