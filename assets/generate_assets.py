#!/usr/bin/env python3
"""Writes the models DualGrasp makes itself (assets/*.obj), in millimetres.

Every model is a closed polyhedron with outward, counter-clockwise triangles; planar faces are
triangulated without extra vertices. Extrusions run along y, symmetric about y = 0, so the face
y = -h is the resting face and +y points away from the table (thesis §3.2).

Run:  python3 assets/generate_assets.py [--out DIR]   (standard library only; by default it
rewrites the files beside it)
The script checks each model before writing it: closed and consistently oriented, positive
volume, every triangle facing its face's outward normal, and the dual signs the thesis gives for
Fig. 1 and Fig. 12 (§3.1.1, §6.1), measured from the volume centroid.
"""
import argparse
import os
from collections import Counter
from fractions import Fraction

OUT = os.path.dirname(os.path.abspath(__file__))


# ---------------------------------------------------------------- vector helpers
def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def newell(points):
    """Area-weighted normal of a planar polygon (right-hand rule over the loop order)."""
    n = [0, 0, 0]
    for i, p in enumerate(points):
        q = points[(i + 1) % len(points)]
        n[0] += (p[1] - q[1]) * (p[2] + q[2])
        n[1] += (p[2] - q[2]) * (p[0] + q[0])
        n[2] += (p[0] - q[0]) * (p[1] + q[1])
    return tuple(n)


# ---------------------------------------------------------------- triangulation
def ear_clip(points, normal):
    """Triangulates a simple planar polygon (no holes) given counter-clockwise about `normal`.
    Returns index triples into `points`; no vertices are added."""
    idx = list(range(len(points)))
    tris = []

    def is_convex(a, b, c):
        return dot(cross(sub(points[b], points[a]), sub(points[c], points[b])), normal) > 0

    def inside(p, a, b, c):
        pa, pb, pc = points[a], points[b], points[c]
        return (dot(cross(sub(pb, pa), sub(p, pa)), normal) >= 0 and
                dot(cross(sub(pc, pb), sub(p, pb)), normal) >= 0 and
                dot(cross(sub(pa, pc), sub(p, pc)), normal) >= 0)

    while len(idx) > 3:
        for k in range(len(idx)):
            a, b, c = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            if not is_convex(a, b, c):
                continue
            if any(inside(points[o], a, b, c) for o in idx if o not in (a, b, c)):
                continue
            tris.append((a, b, c))
            idx.pop(k)
            break
        else:
            raise ValueError("polygon is not simple")
    tris.append(tuple(idx))
    return tris


class Model:
    """Vertices shared by exact coordinates; faces recorded with their name and outward normal."""

    def __init__(self, name):
        self.name = name
        self.vertices = []
        self.index = {}
        self.faces = []  # (label, description, outward normal, [triangles as vertex ids])

    def vid(self, p):
        p = tuple(Fraction(x) for x in p)
        if p not in self.index:
            self.index[p] = len(self.vertices)
            self.vertices.append(p)
        return self.index[p]

    def polygon(self, label, desc, loop, outward):
        """A planar face with one boundary loop, in any orientation; turned to face `outward`."""
        if dot(newell(loop), outward) < 0:
            loop = loop[::-1]
        ids = [self.vid(p) for p in loop]
        tris = [(ids[a], ids[b], ids[c]) for a, b, c in ear_clip(loop, outward)]
        self.faces.append((label, desc, outward, tris))

    def ring(self, label, desc, outer, inner, outward):
        """A planar face with one hole: outer and inner loops of equal length, corresponding
        corners in the same rotational order, split into convex trapezoids."""
        if dot(newell(outer), outward) < 0:
            outer, inner = outer[::-1], inner[::-1]
        tris = []
        n = len(outer)
        for i in range(n):
            o0, o1 = self.vid(outer[i]), self.vid(outer[(i + 1) % n])
            i0, i1 = self.vid(inner[i]), self.vid(inner[(i + 1) % n])
            tris += [(o0, o1, i1), (o0, i1, i0)]
        self.faces.append((label, desc, outward, tris))

    def triangles(self):
        return [t for f in self.faces for t in f[3]]

    # ---- checks
    def check(self):
        tris = self.triangles()
        directed = Counter((t[k], t[(k + 1) % 3]) for t in tris for k in range(3))
        for (a, b), n in directed.items():
            assert n == 1 and directed[(b, a)] == 1, f"{self.name}: edge {a}-{b} not closed/oriented"
        for label, _, outward, ftris in self.faces:
            for t in ftris:
                p = [self.vertices[i] for i in t]
                n = cross(sub(p[1], p[0]), sub(p[2], p[0]))
                assert dot(n, outward) > 0, f"{self.name}: face {label} triangle faces inward"
                assert cross(n, outward) == (0, 0, 0), f"{self.name}: face {label} not planar"
        assert self.volume() > 0, f"{self.name}: volume not positive"

    def volume(self):
        return sum(dot(self.vertices[a], cross(self.vertices[b], self.vertices[c]))
                   for a, b, c in self.triangles()) / 6

    def centroid(self):
        """Volume centroid: tetrahedra from the origin, weighted by their signed volume."""
        v6 = Fraction(0)
        s = (Fraction(0),) * 3
        for a, b, c in self.triangles():
            pa, pb, pc = self.vertices[a], self.vertices[b], self.vertices[c]
            w = dot(pa, cross(pb, pc))
            v6 += w
            s = add(s, tuple(w * (x + y + z) for x, y, z in zip(pa, pb, pc)))
        return tuple(x / (4 * v6) for x in s)

    def dual_sign(self, label, centroid):
        """§3.1.1: + when the outward normal points away from the origin (the centroid)."""
        for lab, _, outward, tris in self.faces:
            if lab == label:
                d = dot(outward, sub(self.vertices[tris[0][0]], centroid))
                assert d != 0, f"{self.name}: face {label} passes through the centroid"
                return "+" if d > 0 else "-"
        raise KeyError(label)

    # ---- output
    def write(self, filename, header_lines):
        self.check()
        path = os.path.join(OUT, filename)
        with open(path, "w", newline="\n") as f:
            f.write(f"# {filename}: {header_lines[0]}\n")
            for line in header_lines[1:]:
                f.write(f"# {line}\n")
            f.write(f"# Units: mm. Made by assets/generate_assets.py (do not edit by hand).\n")
            f.write(f"# {len(self.vertices)} vertices, {len(self.triangles())} triangles, "
                    f"{len(self.faces)} planar faces, volume {fmt(self.volume())} mm^3; "
                    f"triangles counter-clockwise seen from outside.\n")
            # Thesis objects carry their names (core/feature_names.h): each face a group, the
            # vertices named in the order of the v lines.
            names = getattr(self, "vertex_names", None)
            if names:
                assert len(names) == len(self.vertices)
                f.write("#@face-names groups\n")
                f.write("#@vertex-names " + " ".join(names) + "\n")
            f.write(f"o {self.name}\n")
            for i, p in enumerate(self.vertices):
                f.write(f"v {' '.join(fmt(x) for x in p)}\n")
            # Fig. 1 writes its faces A..J in the thesis's order, so face ids and names match it.
            faces = sorted(self.faces, key=lambda f: f[0]) if getattr(self, "thesis_order", False) else self.faces
            for label, desc, _, tris in faces:
                f.write(f"# face {label}: {desc}\n")
                if names:
                    f.write(f"g {label}\n")
                for t in tris:
                    f.write("f " + " ".join(str(i + 1) for i in t) + "\n")
        print(f"wrote {filename}: {len(self.vertices)} V, {len(self.triangles())} T, "
              f"{len(self.faces)} faces, volume {fmt(self.volume())}")


def fmt(x):
    x = Fraction(x)
    if x.denominator == 1:
        return str(x.numerator)
    return f"{float(x):.10g}"


# ---------------------------------------------------------------- constructions
def extrusion(model, section, h, side_labels=None, cap_labels=("A", "J")):
    """Prism over a simple polygon `section` [(x, z), ...] (counter-clockwise in the x-z plot),
    from y = -h to y = +h. Side face k lies on the section edge k -> k+1."""
    top = [(x, h, z) for x, z in section]
    bottom = [(x, -h, z) for x, z in section]
    # Vertex ids follow the thesis' Fig. 1 listing: the top loop, then the bottom loop.
    for p in top + bottom:
        model.vid(p)
    model.polygon(cap_labels[0], f"top cap, y = {h}", top, (0, 1, 0))
    n = len(section)
    for k in range(n):
        (x0, z0), (x1, z1) = section[k], section[(k + 1) % n]
        outward = (z1 - z0, 0, -(x1 - x0))  # right of the edge direction for a CCW x-z loop
        label = side_labels[k] if side_labels else f"S{k + 1}"
        desc = describe_plane(outward, (x0, 0, z0))
        model.polygon(label, desc, [(x0, -h, z0), (x1, -h, z1), (x1, h, z1), (x0, h, z0)], outward)
    model.polygon(cap_labels[1], f"bottom cap, y = {-h} (resting face)", bottom, (0, -1, 0))


def describe_plane(n, p):
    axis = max(range(3), key=lambda i: abs(n[i]))
    if sum(1 for c in n if c != 0) == 1:
        name = "xyz"[axis]
        return f"{name} = {fmt(p[axis])}, outward {'+' if n[axis] > 0 else '-'}{name}"
    return f"outward normal along ({', '.join(fmt(c) for c in n)})"


def section_area(section):
    return sum(Fraction(x0) * z1 - Fraction(x1) * z0
               for (x0, z0), (x1, z1) in zip(section, section[1:] + section[:1])) / 2


# Section edges from v(1) = (I, H) on: H, B, E, F, G, C, D, I (the cyclic order I, H, B, ...).
FIG1_LABELS = ["H", "B", "E", "F", "G", "C", "D", "I"]


def fig1(name, notch_x, notch_floor, X=30, Z=20, h=15):
    """Fig. 1 (§3.1): cross-section edges in cyclic order I, H, B, E, F, G, C, D; E and G are the
    notch's right and left walls, F its floor; A the top (y = +h), J the bottom."""
    e2, e1 = notch_x  # left wall G at x = e2, right wall E at x = e1
    # Corners v(1)..v(8) of the thesis' vertex list: I/H, H/B, B/E, E/F, F/G, G/C, C/D, D/I.
    section = [(X, -Z), (X, Z), (e1, Z), (e1, notch_floor), (e2, notch_floor), (e2, Z), (-X, Z),
               (-X, -Z)]
    m = Model(name)
    m.thesis_order = True
    extrusion(m, section, h, FIG1_LABELS)
    m.vertex_names = [f"v({k + 1})" for k in range(len(m.vertices))]  # the thesis' vertex list
    return m, section


def main():
    # ---- Fig. 1, two readings of the signs
    off, sec = fig1("fig1_offcentre_notch", notch_x=(5, 25), notch_floor=-10)
    c = off.centroid()
    signs = {lab: off.dual_sign(lab, c) for lab in "ABCDEFGHIJ"}
    # The face list as printed: E and F negative, G positive (G's wall lies beyond the centroid).
    assert signs == dict(A="+", B="+", C="+", D="+", E="-", F="-", G="+", H="+", I="+", J="+"), signs
    assert len(off.vertices) == 16
    off.write("fig1-offcentre-notch.obj", [
        "the object of the thesis' Fig. 1 (§3.1) with an off-centre notch; the project's default model.",
        "Prism along y (A: top y = +15, J: bottom y = -15, the resting face) over the x-z section",
        "with edges I (z = -20), H (x = +30), B (z = +20), E (notch right wall x = 25, outward -x),",
        "F (notch floor z = -10, outward +z), G (notch left wall x = 5, outward +x), C (z = +20),",
        "D (x = -30). Vertices are v(1)..v(16) of the thesis' vertex list.",
        f"Volume centroid ({', '.join(fmt(x) for x in c)}); dual signs from it: "
        + " ".join(f"{k}{v}" for k, v in signs.items()) + " (the printed face list)."])

    cen, sec = fig1("fig1_centred_notch", notch_x=(-10, 10), notch_floor=-10)
    c = cen.centroid()
    signs = {lab: cen.dual_sign(lab, c) for lab in "ABCDEFGHIJ"}
    # The text of §3.1.1: E, F and G negative; the centroid lies in the notch.
    assert signs == dict(A="+", B="+", C="+", D="+", E="-", F="-", G="-", H="+", I="+", J="+"), signs
    assert -10 < c[0] < 10 and -10 < c[2] < 20, "centroid should lie in the notch"
    assert len(cen.vertices) == 16
    cen.write("fig1-centred-notch.obj", [
        "the object of the thesis' Fig. 1 (§3.1) with a deep centred notch.",
        "Prism along y (A: top y = +15, J: bottom y = -15, the resting face) over the x-z section",
        "with edges I (z = -20), H (x = +30), B (z = +20), E (notch right wall x = 10, outward -x),",
        "F (notch floor z = -10, outward +z), G (notch left wall x = -10, outward +x), C (z = +20),",
        "D (x = -30). Vertices are v(1)..v(16) of the thesis' vertex list.",
        f"Volume centroid ({', '.join(fmt(x) for x in c)}) lies in the notch; dual signs from it: "
        + " ".join(f"{k}{v}" for k, v in signs.items()) + " (E, F, G negative as §3.1.1 says)."])

    # ---- cube, 40 mm
    cube = Model("cube")
    extrusion(cube, [(-20, -20), (20, -20), (20, 20), (-20, 20)], 20)
    cube.write("cube.obj", ["a 40 mm cube centred on the origin."])

    # ---- L-block: concave, 8 faces
    lsec = [(-20, -20), (20, -20), (20, -5), (-5, -5), (-5, 20), (-20, 20)]
    lb = Model("l_block")
    extrusion(lb, lsec, 15)
    assert len(lb.faces) == 8
    lb.write("l-block.obj", [
        "an L-shaped extrusion (concave, 8 faces): x-z section",
        " ".join(f"({x}, {z})" for x, z in lsec) + ", y from -15 to +15."])

    # ---- block with a square through-hole along z
    X, Y, Z, a = 25, 15, 20, 8
    hb = Model("through_hole_block")
    outer = lambda z: [(-X, -Y, z), (X, -Y, z), (X, Y, z), (-X, Y, z)]
    inner = lambda z: [(-a, -a, z), (a, -a, z), (a, a, z), (-a, a, z)]
    hb.ring("Zp", f"z = {Z}, outward +z, with the hole", outer(Z), inner(Z), (0, 0, 1))
    hb.ring("Zm", f"z = {-Z}, outward -z, with the hole", outer(-Z), inner(-Z), (0, 0, -1))
    for k in range(4):
        p0, p1 = outer(-Z)[k], outer(-Z)[(k + 1) % 4]
        n = (p1[1] - p0[1], -(p1[0] - p0[0]), 0)
        hb.polygon(f"O{k + 1}", "outer wall, " + describe_plane(n, p0),
                   [p0, p1, (p1[0], p1[1], Z), (p0[0], p0[1], Z)], n)
    for k in range(4):
        p0, p1 = inner(-Z)[k], inner(-Z)[(k + 1) % 4]
        n = (-(p1[1] - p0[1]), p1[0] - p0[0], 0)  # hole walls face the hole's axis
        hb.polygon(f"W{k + 1}", "hole wall, " + describe_plane(n, p0),
                   [p0, p1, (p1[0], p1[1], Z), (p0[0], p0[1], Z)], n)
    hb.write("through-hole-block.obj", [
        f"a {2 * X} x {2 * Y} x {2 * Z} mm block (x, y, z) with a {2 * a} x {2 * a} mm square",
        "through-hole along z: the faces z = +-20 each have one hole loop; opposite hole walls face",
        "each other."])

    # ---- convex polyhedron: centrally symmetric hexagonal prism with two corners chamfered
    hexagon = [(30, 0), (15, 25), (-15, 25), (-30, 0), (-15, -25), (15, -25)]
    h = 15
    cp = Model("convex_polyhedron")

    top = [(x, h, z) for x, z in hexagon]
    bot = [(x, -h, z) for x, z in hexagon]
    # Corners cut off: each is replaced by the points 1/5 of the way along its three edges.
    corners = {top[0]: [top[1], top[5], bot[0]], bot[3]: [bot[2], bot[4], top[3]]}
    cuts = {c: {q: add(c, tuple(Fraction(1, 5) * d for d in sub(q, c))) for q in nbrs}
            for c, nbrs in corners.items()}

    def cut_loop(loop):
        """Replaces a cut corner by its cut points toward the previous and the next loop vertex."""
        out = []
        for i, p in enumerate(loop):
            if p in cuts:
                out += [cuts[p][loop[i - 1]], cuts[p][loop[(i + 1) % len(loop)]]]
            else:
                out.append(p)
        return out

    cp.polygon("T", "top cap y = 15 (heptagon)", cut_loop(top), (0, 1, 0))
    cp.polygon("B", "bottom cap y = -15, resting face (heptagon)", cut_loop(bot), (0, -1, 0))
    for k in range(6):
        (x0, z0), (x1, z1) = hexagon[k], hexagon[(k + 1) % 6]
        n = (z1 - z0, 0, -(x1 - x0))
        loop = cut_loop([(x0, -h, z0), (x1, -h, z1), (x1, h, z1), (x0, h, z0)])
        cp.polygon(f"S{k + 1}", ("pentagon, " if len(loop) == 5 else "rectangle, ")
                   + describe_plane(n, (x0, 0, z0)), loop, n)
    for k, (corner, cut) in enumerate(cuts.items()):
        tri = list(cut.values())
        n = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]))
        if dot(n, sub(corner, tri[0])) < 0:  # outward: toward the removed corner
            n = tuple(-x for x in n)
        cp.polygon(f"K{k + 1}", "chamfer triangle", tri, n)
    # Convex: every vertex on or inside every face plane.
    for label, _, n, tris in cp.faces:
        p0 = cp.vertices[tris[0][0]]
        assert all(dot(n, sub(v, p0)) <= 0 for v in cp.vertices), f"not convex at {label}"
    cp.write("convex-polyhedron.obj", [
        "a convex polyhedron: a centrally symmetric hexagonal prism (section",
        " ".join(f"({x}, {z})" for x, z in hexagon) + " in x-z, y from -15 to +15)",
        "with the corners (30, 15, 0) and (-30, -15, 0) chamfered off 1/5 along each edge:",
        "heptagon caps, pentagon and rectangle sides, two triangles; caps and sides keep",
        "their parallel pairs."])

    # ---- Fig. 12 comb: an E-shaped extrusion, arms pointing +x
    zA, zB, zC, zD, zE, zF = 25, 15, 5, -5, -15, -25
    xl, xs, xt = -30, -15, 30  # spine left wall, spine right wall (slot bottoms), arm tips
    esec = [(xl, zF), (xt, zF), (xt, zE), (xs, zE), (xs, zD), (xt, zD), (xt, zC), (xs, zC),
            (xs, zB), (xt, zB), (xt, zA), (xl, zA)]
    # Fig. 12 names the horizontal faces A-F; the others continue the letters: G the spine's
    # left wall, H and I the upper and lower slot bottoms, J, K, L the upper, middle and lower
    # arm tips, M the cap y = +15, N the resting face y = -15.
    labels = ["F", "L", "E", "I", "D", "K", "C", "H", "B", "J", "A", "G"]
    comb = Model("fig12_comb")
    extrusion(comb, esec, 15, labels, cap_labels=("M", "N"))
    # The thesis lists no vertices for Fig. 12: v(1)..v(24) in the file's order (top loop, then
    # the bottom loop, each from the corner (-30, -25) in x-z).
    comb.vertex_names = [f"v({k + 1})" for k in range(len(comb.vertices))]
    c = comb.centroid()
    signs = {lab: comb.dual_sign(lab, c) for lab in "ABCDEF"}
    # §6.1, Fig. 12: A+ B- C+ D+ E- F+ with the centroid between C and D.
    assert signs == dict(A="+", B="-", C="+", D="+", E="-", F="+"), signs
    assert zD < c[2] < zC and xs < c[0] < xt, "centroid should lie inside the middle arm"
    comb.write("fig12-comb.obj", [
        "the concave object of the thesis' Fig. 12 (§6.1): an E-shaped extrusion along y",
        "(y from -15 to +15, the face y = -15 rests on the table) with the arms pointing +x.",
        f"Horizontal faces: A top z = {zA} (+), B under the upper arm z = {zB} (-), C top of the",
        f"middle arm z = {zC} (+), D under the middle arm z = {zD} (+), E top of the lower arm",
        f"z = {zE} (-), F bottom z = {zF} (+); signs from the volume centroid",
        f"({', '.join(fmt(x) for x in c)}), inside the middle arm. A'F', A'D', A'B', F'E' are",
        "grasp-able pairs; B'C' and E'D' are slot walls facing each other.",
        "Other faces: G spine left wall x = -30, H/I upper/lower slot bottoms x = -15,",
        "J/K/L upper/middle/lower arm tips x = 30 (one plane, one dual point), M cap y = 15,",
        "N resting face y = -15. Vertices v(1)..v(24) in the order of the v lines."])


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=OUT, help="folder to write into (default: assets/)")
    OUT = parser.parse_args().out
    os.makedirs(OUT, exist_ok=True)
    main()
