#!/usr/bin/env python3
"""Writes tagged PSC test inputs (MEDIT .mesh, README input format) for fcm-tet.

Good parts: cube, long box, L-shaped prism (reflex crease), cylinder (closed circular creases and
a seam crease with the side patch on both sides, tagged like FreeCAD's Part cylinder), washer
(the cylinder with a bore: a concave curved patch), wedge
(acute 30-degree crease), thin plate (creases closer than max-size).
Bad parts: open, flipped, self-intersecting, untagged, untagged crease, truncated, NaN, bad index,
negative count. Size fields (--size-field) for the long box, good and bad.  Usage: make_psc.py OUTDIR
"""
import math
import os
import sys


class Psc:
    """Triangles, crease segments and corners with B-rep tags; vertices merged by position."""

    def __init__(self):
        self.points, self.refs, self.index = [], [], {}
        self.triangles, self.edges, self.corners = [], [], []
        self.patch_subdomains = []  # (patch, inner, outer) of a multi-solid part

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
        if self.patch_subdomains:
            out += ["PatchSubdomains", str(len(self.patch_subdomains))]
            out += ["%d %d %d" % entry for entry in self.patch_subdomains]
        return "\n".join(out + ["End", ""])


def steps(a, b, n):
    return [a + (b - a) * k / n for k in range(n + 1)]


def extrude_sides(psc, polygon, height, divisions, layers):
    """Side faces, creases and corners of a prism over a counter-clockwise polygon whose edge e is
    split in divisions[e]. Tags: side faces 1..n, bottom n+1, top n+2 (caps are the caller's);
    edges: bottom 1..n, top n+1..2n, vertical 2n+1..3n; vertices: bottom 1..n, top n+1..2n."""
    n = len(polygon)
    zs = steps(0.0, height, layers)
    for e, ((x0, y0), (x1, y1)) in enumerate(zip(polygon, polygon[1:] + polygon[:1])):
        m = divisions[e]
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


def cap(psc, corners, z, patch, up):
    """Triangle or quad (corners given as grid points) emitted for the bottom (-z) or top cap."""
    q = [psc.vertex(x, y, z) for x, y in corners]
    if len(q) == 3:
        psc.triangle(*(q if up else q[::-1]), patch)
    else:
        psc.quad(*(q if up else q[::-1]), patch)


def prism(polygon, height, cell):
    """Extrudes a counter-clockwise rectilinear polygon whose coordinates are multiples of `cell`;
    the caps are a lattice of cells. Tags as extrude_sides."""
    psc, n = Psc(), len(polygon)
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
            if inside(x0 + cell / 2, y0 + cell / 2):
                square = [(x0, y0), (x0 + cell, y0), (x0 + cell, y0 + cell), (x0, y0 + cell)]
                cap(psc, square, 0.0, n + 1, False)
                cap(psc, square, height, n + 2, True)
    divisions = [round(math.hypot(x1 - x0, y1 - y0) / cell)
                 for (x0, y0), (x1, y1) in zip(polygon, polygon[1:] + polygon[:1])]
    extrude_sides(psc, polygon, height, divisions, max(2, round(height / cell)))
    return psc


def wedge(angle_degrees, length, height, n=8, layers=4):
    """Triangular prism with an acute crease of `angle_degrees` along z at the origin; the caps
    are a barycentric grid with n divisions per edge."""
    psc = Psc()
    a, b, c = (0.0, 0.0), (length, 0.0), (length, length * math.tan(math.radians(angle_degrees)))

    def grid(i, j):  # point i/n along a->b, then j/n of the way towards c
        return (a[0] + (i * (b[0] - a[0]) + j * (c[0] - b[0])) / n, a[1] + (i * (b[1] - a[1]) + j * (c[1] - b[1])) / n)

    for i in range(n):
        for j in range(i + 1):
            triangles = [[grid(i, j), grid(i + 1, j), grid(i + 1, j + 1)]]
            if j < i:
                triangles.append([grid(i, j), grid(i + 1, j + 1), grid(i, j + 1)])
            for t in triangles:
                cap(psc, t, 0.0, 4, False)
                cap(psc, t, height, 5, True)
    extrude_sides(psc, [a, b, c], height, [n, n, n], layers)
    return psc


def box(lx, ly, lz, cell):
    return prism([(0.0, 0.0), (lx, 0.0), (lx, ly), (0.0, ly)], lz, cell)


def box_assembly(boxes, cell):
    """Axis-aligned boxes (x0, y0, z0, x1, y1, z1) meeting face to face, as FreeCAD's
    BooleanFragments makes them: a face shared by two boxes is one interface patch between the
    two solids; every rectangle edge is a crease, every rectangle corner a corner. Box faces must
    match exactly where boxes touch."""
    psc = Psc()
    faces = {}  # rectangle (frozen corner set) -> [patch, inner, outer]
    edge_ids, corner_ids = {}, {}
    for solid, (x0, y0, z0, x1, y1, z1) in enumerate(boxes, start=1):
        lo, hi = (x0, y0, z0), (x1, y1, z1)
        for axis in range(3):
            for side, value in ((-1, lo[axis]), (1, hi[axis])):
                u, v = (axis + 1) % 3, (axis + 2) % 3
                def at(a, b):
                    p = [0.0] * 3
                    p[axis], p[u], p[v] = value, a, b
                    return tuple(p)
                rect = [at(lo[u], lo[v]), at(hi[u], lo[v]), at(hi[u], hi[v]), at(lo[u], hi[v])]
                key = frozenset(rect)
                if key in faces:
                    faces[key][2] = solid  # the second box behind this face: an interface
                    continue
                patch = len(faces) + 1
                faces[key] = [patch, solid, 0]
                nu = max(1, round((hi[u] - lo[u]) / cell))
                nv = max(1, round((hi[v] - lo[v]) / cell))
                us, vs = steps(lo[u], hi[u], nu), steps(lo[v], hi[v], nv)
                for i in range(nu):
                    for j in range(nv):
                        q = [psc.vertex(*at(us[i], vs[j])), psc.vertex(*at(us[i + 1], vs[j])),
                             psc.vertex(*at(us[i + 1], vs[j + 1])), psc.vertex(*at(us[i], vs[j + 1]))]
                        psc.quad(*(q if side > 0 else q[::-1]), patch)  # outward of this box
                for a, b in zip(rect, rect[1:] + rect[:1]):
                    edge = frozenset((a, b))
                    if edge in edge_ids:
                        continue
                    edge_ids[edge] = len(edge_ids) + 1
                    n = nu if a[u] != b[u] else nv
                    psc.crease([psc.vertex(*(a[k] + (b[k] - a[k]) * t / n for k in range(3)))
                                for t in range(n + 1)], edge_ids[edge])
                for corner in rect:
                    if corner not in corner_ids:
                        corner_ids[corner] = len(corner_ids) + 1
                        psc.corner(psc.vertex(*corner), corner_ids[corner])
    psc.patch_subdomains = sorted(tuple(entry) for entry in faces.values())
    return psc


def cylinder(radius, height, sectors=32, layers=4, rings=3):
    """FreeCAD's Part cylinder tags: Face1 side, Face2 top, Face3 bottom; Edge1 top circle,
    Edge2 seam (side patch on both sides), Edge3 bottom circle; Vertex1 top, Vertex2 bottom."""
    return _revolved(radius, 0.0, height, sectors, layers, rings)


def washer(radius, hole_radius, height, sectors=32, layers=4, rings=3):
    """The cylinder with a coaxial hole (a concave curved patch, as a plate's bore): tags as the
    cylinder, plus Face4 the hole's side, Edge4-6 its top circle, seam and bottom circle,
    Vertex3-4 its seam ends."""
    return _revolved(radius, hole_radius, height, sectors, layers, rings)


def _revolved(radius, hole_radius, height, sectors, layers, rings):
    psc = Psc()
    angles = [2 * math.pi * k / sectors for k in range(sectors)]

    def ring(r, z):
        return [psc.vertex(r * math.cos(a), r * math.sin(a), z) for a in angles]

    zs = steps(0.0, height, layers)

    def wall(r, patch, outward, first_crease, first_corner):
        side = [ring(r, z) for z in zs]
        for l in range(layers):
            for k in range(sectors):
                k1 = (k + 1) % sectors
                q = [side[l][k], side[l][k1], side[l + 1][k1], side[l + 1][k]]
                psc.quad(*(q if outward else q[::-1]), patch)
        psc.crease(side[-1] + side[-1][:1], first_crease)
        psc.crease([side[l][0] for l in range(layers + 1)], first_crease + 1)
        psc.crease(side[0] + side[0][:1], first_crease + 2)
        psc.corner(side[-1][0], first_corner)
        psc.corner(side[0][0], first_corner + 1)

    wall(radius, 1, True, 1, 1)
    if hole_radius > 0:
        wall(hole_radius, 4, False, 4, 3)
    for z, patch, up in ((height, 2, True), (0.0, 3, False)):
        radii = [hole_radius + (radius - hole_radius) * m / rings for m in range(rings + 1)]
        circles = [ring(r, z) for r in radii[1:]] if hole_radius == 0 else [ring(r, z) for r in radii]
        for k in range(sectors):
            k1 = (k + 1) % sectors
            if hole_radius == 0:
                tri = (psc.vertex(0.0, 0.0, z), circles[0][k], circles[0][k1])
                psc.triangle(*(tri if up else tri[::-1]), patch)
            for m in range(len(circles) - 1):
                q = [circles[m][k], circles[m + 1][k], circles[m + 1][k1], circles[m][k1]]
                psc.quad(*(q if up else q[::-1]), patch)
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


def bad_multi_solid_inputs():
    """A patch with one subdomain on both sides, and the interface listed the wrong way round
    (Solid1's shell then points inward across it)."""
    def two_boxes(edit):
        psc = box_assembly([(0, 0, 0, 10, 10, 5), (0, 0, 5, 10, 10, 10)], 5.0)
        psc.patch_subdomains = [edit(entry) for entry in psc.patch_subdomains]
        return psc.text()
    return {
        "bad_same_sides": two_boxes(lambda e: (e[0], e[1], e[1]) if e[2] else e),
        "bad_interface_sides": two_boxes(lambda e: (e[0], e[2], e[1]) if e[2] else e),
    }


def size_field(size_at, box_min, box_max, counts):
    """A background grid over a box and its sizes size_at(x, y, z) (MEDIT .mesh and .sol texts;
    the .mesh also has a section of Mmg's and one tetrahedron, which fcm-tet skips)."""
    axes = [[lo + (hi - lo) * i / (n - 1) for i in range(n)] for lo, hi, n in zip(box_min, box_max, counts)]
    points = [(x, y, z) for x in axes[0] for y in axes[1] for z in axes[2]]
    mesh = ["MeshVersionFormatted 2", "Dimension 3", "Vertices", str(len(points))]
    mesh += ["%.17g %.17g %.17g 0" % p for p in points]
    mesh += ["RequiredVertices", "1", "1", "Tetrahedra", "1", "1 2 %d %d 0" % (counts[2] + 1, counts[1] * counts[2] + 1), "End", ""]
    sizes = ["%.17g" % size_at(*p) for p in points]
    return "\n".join(mesh), sizes


def sol_text(sizes, count=None, field="1 1"):
    header = ["MeshVersionFormatted 2", "Dimension 3", "SolAtVertices", str(len(sizes) if count is None else count), field]
    return "\n".join(header + sizes + ["End", ""])


def write_size_fields(outdir):
    """field_long_box: 1 mm at x = 0 growing to 6 mm at x = 100 over the long box; bad variants.
    field_wedge_spot: 0.05 mm at (9, 2.5, 2.5) on the wedge's far side, growing by 0.3 mm/mm up
    to 2 mm, as the pipeline's local refinement grades a spot (a grid node sits on the spot)."""
    mesh, sizes = size_field(lambda x, y, z: 1.0 + 0.05 * x, (-1.0, -1.0, -1.0), (101.0, 11.0, 11.0), (13, 3, 3))
    negative = sizes[:2] + ["-0.5"] + sizes[3:]
    files = {
        "field_long_box.mesh": mesh,
        "field_long_box.sol": sol_text(sizes),
        "bad_field_count.sol": sol_text(sizes[:-1]),
        "bad_field_type.sol": sol_text(sizes, field="1 3"),
        "bad_field_truncated.sol": sol_text(sizes[:-5], count=len(sizes)).replace("End\n", ""),
        "bad_field_negative.sol": sol_text(negative),
        "bad_field_nan.sol": sol_text(sizes[:6] + ["nan"] + sizes[7:]),
        "bad_field_no_section.sol": "MeshVersionFormatted 2\nDimension 3\nEnd\n",
    }
    spot = (9.0, 2.5, 2.5)
    wedge_mesh, wedge_sizes = size_field(lambda *p: min(2.0, 0.05 + 0.3 * math.dist(p, spot)),
                                         (-1.0, -1.0, -1.0), (11.0, 7.0, 6.0), (25, 17, 15))
    files.update({"field_wedge_spot.mesh": wedge_mesh, "field_wedge_spot.sol": sol_text(wedge_sizes)})
    for name, text in files.items():
        with open(os.path.join(outdir, name), "w") as f:
            f.write(text)


def main(outdir):
    os.makedirs(outdir, exist_ok=True)
    cube = lambda: box(10.0, 10.0, 10.0, 2.5)
    parts = {
        "cube": cube().text(),
        "long_box": box(100.0, 10.0, 10.0, 2.5).text(),
        "l_prism": prism([(0.0, 0.0), (20.0, 0.0), (20.0, 10.0), (10.0, 10.0), (10.0, 20.0), (0.0, 20.0)],
                         10.0, 2.5).text(),
        "cylinder": cylinder(5.0, 10.0).text(),
        "washer": washer(10.0, 5.0, 3.0, sectors=24, layers=2, rings=2).text(),
        "wedge": wedge(30.0, 10.0, 5.0).text(),
        "wedge3": wedge(3.0, 10.0, 5.0).text(),
        "plate": box(20.0, 20.0, 1.0, 1.0).text(),
        # Multi-solid: two boxes sharing a face (creases with 3 patches), four boxes around one
        # vertical edge (a crease with 4 interface patches), and the bad variants.
        "two_boxes": box_assembly([(0, 0, 0, 10, 10, 5), (0, 0, 5, 10, 10, 10)], 2.5).text(),
        "four_boxes": box_assembly([(0, 0, 0, 5, 5, 8), (5, 0, 0, 10, 5, 8), (0, 5, 0, 5, 10, 8),
                                    (5, 5, 0, 10, 10, 8)], 2.5).text(),
    }
    parts.update(bad_multi_solid_inputs())
    parts.update(bad_inputs(cube))
    for name, text in parts.items():
        with open(os.path.join(outdir, name + ".mesh"), "w") as f:
            f.write(text)
    write_size_fields(outdir)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
