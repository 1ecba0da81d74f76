#!/usr/bin/env python3
"""Writes tagged PSC test inputs (MEDIT .mesh, README input format) for fcm-tet.

Good parts: cube, long box, L-shaped prism (reflex crease), cylinder (closed circular creases and
a seam crease with the side patch on both sides, tagged like FreeCAD's Part cylinder).
Bad parts: open, flipped, self-intersecting, untagged, untagged crease, truncated, NaN, bad index,
negative count.  Usage: make_psc.py OUTDIR
"""
import math
import os
import sys


class Psc:
    """Triangles, crease segments and corners with B-rep tags; vertices merged by position."""

    def __init__(self):
        self.points, self.refs, self.index = [], [], {}
        self.triangles, self.edges, self.corners = [], [], []

    def vertex(self, x, y, z):
        key = (round(x, 9), round(y, 9), round(z, 9))
        if key not in self.index:
            self.index[key] = len(self.points)
            self.points.append((x, y, z))
            self.refs.append(0)
        return self.index[key]

    def triangle(self, a, b, c, patch):
        self.triangles.append((a, b, c, patch))

    def quad(self, a, b, c, d, patch):
        """a b c d counter-clockwise seen from outside."""
        self.triangle(a, b, c, patch)
        self.triangle(a, c, d, patch)

    def crease(self, polyline, crease_id):
        for a, b in zip(polyline, polyline[1:]):
            self.edges.append((a, b, crease_id))

    def corner(self, v, brep_vertex):
        self.refs[v] = brep_vertex
        self.corners.append(v)

    def text(self):
        out = ["MeshVersionFormatted 2", "Dimension 3", "Vertices", str(len(self.points))]
        out += ["%.17g %.17g %.17g %d" % (p + (r,)) for p, r in zip(self.points, self.refs)]
        out += ["Triangles", str(len(self.triangles))]
        out += ["%d %d %d %d" % (a + 1, b + 1, c + 1, r) for a, b, c, r in self.triangles]
        out += ["Edges", str(len(self.edges))]
        out += ["%d %d %d" % (a + 1, b + 1, r) for a, b, r in self.edges]
        out += ["Corners", str(len(self.corners))] + [str(v + 1) for v in self.corners]
        return "\n".join(out + ["End", ""])


def steps(a, b, n):
    return [a + (b - a) * k / n for k in range(n + 1)]


def prism(polygon, height, cell):
    """Extrudes a counter-clockwise rectilinear polygon whose coordinates are multiples of `cell`.
    Tags: side faces 1..n (one per polygon edge), bottom n+1, top n+2; edges: bottom 1..n,
    top n+1..2n, vertical 2n+1..3n; vertices: bottom 1..n, top n+1..2n."""
    psc, n = Psc(), len(polygon)
    layers = max(2, round(height / cell))
    xs, ys = [p[0] for p in polygon], [p[1] for p in polygon]
    nx, ny = round((max(xs) - min(xs)) / cell), round((max(ys) - min(ys)) / cell)

    def inside(x, y):  # ray parity; cell centers never lie on the polygon
        hit = False
        for (x0, y0), (x1, y1) in zip(polygon, polygon[1:] + polygon[:1]):
            if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                hit = not hit
        return hit

    for i in range(nx):
        for j in range(ny):
            x0, y0 = min(xs) + i * cell, min(ys) + j * cell
            if not inside(x0 + cell / 2, y0 + cell / 2):
                continue
            for z, patch, up in ((0.0, n + 1, False), (height, n + 2, True)):
                q = [psc.vertex(x0, y0, z), psc.vertex(x0 + cell, y0, z),
                     psc.vertex(x0 + cell, y0 + cell, z), psc.vertex(x0, y0 + cell, z)]
                psc.quad(*(q if up else q[::-1]), patch)
    zs = steps(0.0, height, layers)
    for e, ((x0, y0), (x1, y1)) in enumerate(zip(polygon, polygon[1:] + polygon[:1])):
        m = round(math.hypot(x1 - x0, y1 - y0) / cell)
        us = list(zip(steps(x0, x1, m), steps(y0, y1, m)))
        for k in range(m):
            for l in range(layers):
                (ax, ay), (bx, by) = us[k], us[k + 1]
                psc.quad(psc.vertex(ax, ay, zs[l]), psc.vertex(bx, by, zs[l]),
                         psc.vertex(bx, by, zs[l + 1]), psc.vertex(ax, ay, zs[l + 1]), e + 1)
        psc.crease([psc.vertex(x, y, 0.0) for x, y in us], e + 1)
        psc.crease([psc.vertex(x, y, height) for x, y in us], n + e + 1)
        psc.crease([psc.vertex(x0, y0, z) for z in zs], 2 * n + e + 1)
    for k, (x, y) in enumerate(polygon):
        psc.corner(psc.vertex(x, y, 0.0), k + 1)
        psc.corner(psc.vertex(x, y, height), n + k + 1)
    return psc


def box(lx, ly, lz, cell):
    return prism([(0.0, 0.0), (lx, 0.0), (lx, ly), (0.0, ly)], lz, cell)


def cylinder(radius, height, sectors=32, layers=4, rings=3):
    """FreeCAD's Part cylinder tags: Face1 side, Face2 top, Face3 bottom; Edge1 top circle,
    Edge2 seam (side patch on both sides), Edge3 bottom circle; Vertex1 top, Vertex2 bottom."""
    psc = Psc()
    angles = [2 * math.pi * k / sectors for k in range(sectors)]

    def ring(r, z):
        return [psc.vertex(r * math.cos(a), r * math.sin(a), z) for a in angles]

    zs = steps(0.0, height, layers)
    side = [ring(radius, z) for z in zs]
    for l in range(layers):
        for k in range(sectors):
            k1 = (k + 1) % sectors
            psc.quad(side[l][k], side[l][k1], side[l + 1][k1], side[l + 1][k], 1)
    for z, patch, up in ((height, 2, True), (0.0, 3, False)):
        circles = [ring(radius * m / rings, z) for m in range(1, rings + 1)]
        center = psc.vertex(0.0, 0.0, z)
        for k in range(sectors):
            k1 = (k + 1) % sectors
            tri = (center, circles[0][k], circles[0][k1])
            psc.triangle(*(tri if up else tri[::-1]), patch)
            for m in range(rings - 1):
                q = [circles[m][k], circles[m + 1][k], circles[m + 1][k1], circles[m][k1]]
                psc.quad(*(q if up else q[::-1]), patch)
    psc.crease(side[-1] + side[-1][:1], 1)
    psc.crease([side[l][0] for l in range(layers + 1)], 2)
    psc.crease(side[0] + side[0][:1], 3)
    psc.corner(side[-1][0], 1)
    psc.corner(side[0][0], 2)
    return psc


def bad_inputs(cube):
    """name -> file text; the cube is corrupted in one way each."""
    def variant(change):
        psc = cube()
        change(psc)
        return psc.text()

    def open_box(p):
        p.triangles = [t for t in p.triangles if t[3] != 6]

    def flipped(p):
        a, b, c, r = p.triangles[0]
        p.triangles[0] = (a, c, b, r)

    def untagged(p):
        a, b, c, _ = p.triangles[5]
        p.triangles[5] = (a, b, c, 0)

    def untagged_crease(p):
        p.edges = [e for e in p.edges if e[2] != 1]

    def self_intersecting(p):
        other = box(10.0, 10.0, 10.0, 2.5)
        base = len(p.points)
        p.points += [(x + 5, y + 5, z + 5) for x, y, z in other.points]
        p.refs += [r + 8 if r else 0 for r in other.refs]
        p.triangles += [(a + base, b + base, c + base, r + 6) for a, b, c, r in other.triangles]
        p.edges += [(a + base, b + base, r + 12) for a, b, r in other.edges]
        p.corners += [v + base for v in other.corners]

    good = cube().text()
    lines = good.split("\n")
    nan_lines = list(lines)
    nan_lines[4] = "nan 0 0 0"
    bad_index = good.replace("\nTriangles\n%d\n" % len(cube().triangles),
                             "\nTriangles\n%d\n1 2 99999 1\n" % (len(cube().triangles) + 1))
    return {
        "bad_open": variant(open_box),
        "bad_flipped": variant(flipped),
        "bad_untagged": variant(untagged),
        "bad_untagged_crease": variant(untagged_crease),
        "bad_self_intersection": variant(self_intersecting),
        "bad_truncated": good[: len(good) * 3 // 5],
        "bad_nan": "\n".join(nan_lines),
        "bad_index": bad_index,
        "bad_negative_count": good.replace("Vertices\n", "Vertices\n-", 1).replace("-%d" % len(cube().points), "-5", 1),
    }


def main(outdir):
    os.makedirs(outdir, exist_ok=True)
    cube = lambda: box(10.0, 10.0, 10.0, 2.5)
    parts = {
        "cube": cube().text(),
        "long_box": box(100.0, 10.0, 10.0, 2.5).text(),
        "l_prism": prism([(0.0, 0.0), (20.0, 0.0), (20.0, 10.0), (10.0, 10.0), (10.0, 20.0), (0.0, 20.0)],
                         10.0, 2.5).text(),
        "cylinder": cylinder(5.0, 10.0).text(),
    }
    parts.update(bad_inputs(cube))
    for name, text in parts.items():
        with open(os.path.join(outdir, name + ".mesh"), "w") as f:
            f.write(text)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
