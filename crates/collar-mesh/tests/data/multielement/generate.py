"""Writes the three-element high-lift airfoil mesh of collar-mesh's deformation tests.

Run from this folder with the `gmsh` Python package (PyPI, 4.15):
`python generate.py [SCALE]` (SCALE > 1 refines; default 1 writes `multielement.msh`, other scales
write `multielement_SCALE.msh`).

Geometry (chord of the main element 1 m, x downstream, y up, 2-D in the xy plane):
- slat: NACA 2412 of chord 0.16 m, trailing edge at (0, 0.06) and leading edge at (-0.155, 0.02)
  (hinge for the deflection: its trailing edge);
- main: NACA 2412 of chord 1 m, leading edge at the origin;
- flap: NACA 2412 of chord 0.30 m, leading edge at (0.97, -0.045), chord line horizontal
  (hinge: its leading edge).
Closed trailing edges (thickness coefficient -0.1036). A boundary layer of quadrilaterals (first
height 4e-4 m, ratio 1.2, 7 layers, fans at the trailing edges) around each element, triangles
outside, far field a circle of radius 12 m. Physical curves `slat`, `main`, `flap`, `farfield`;
the reader extrudes the planar mesh to one 1 m layer with `front`/`back` patches. MSH 4.1 binary.
"""

import math
import sys

import gmsh


def naca4(m, p, t, n):
    """Upper surface TE->LE then lower surface LE->TE (without repeating the LE), unit chord."""
    xs = [0.5 * (1 - math.cos(math.pi * i / n)) for i in range(n + 1)]

    def surf(x):
        yt = 5 * t * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
        if x < p:
            yc, dy = m / p**2 * (2 * p * x - x * x), 2 * m / p**2 * (p - x)
        else:
            yc, dy = m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x * x), 2 * m / (1 - p) ** 2 * (p - x)
        th = math.atan(dy)
        return (x - yt * math.sin(th), yc + yt * math.cos(th)), (x + yt * math.sin(th), yc - yt * math.cos(th))

    upper = [surf(x)[0] for x in reversed(xs)]
    lower = [surf(x)[1] for x in xs[1:]]
    return upper, lower


def place(pts, chord, le, te_dir):
    c, s = te_dir
    return [(le[0] + chord * (x * c - y * s), le[1] + chord * (x * s + y * c)) for x, y in pts]


def element(name, chord, le, angle_to_te, size, n):
    upper, lower = naca4(0.02, 0.4, 0.12, n)
    d = (math.cos(angle_to_te), math.sin(angle_to_te))
    upper, lower = place(upper, chord, le, d), place(lower, chord, le, d)
    geo = gmsh.model.geo
    up = [geo.addPoint(x, y, 0, size) for x, y in upper]
    lo = [geo.addPoint(x, y, 0, size) for x, y in lower[:-1]] + [up[0]]
    le_pt = up[-1]
    c1 = geo.addSpline(up)
    c2 = geo.addSpline([le_pt] + lo)
    return name, [c1, c2], up[0]


def main(scale):
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("multielement")
    geo = gmsh.model.geo
    h = 1.0 / scale
    slat_le, slat_te = (-0.155, 0.02), (0.0, 0.06)
    slat_chord = math.hypot(slat_te[0] - slat_le[0], slat_te[1] - slat_le[1])
    slat_angle = math.atan2(slat_te[1] - slat_le[1], slat_te[0] - slat_le[0])
    elements = [
        element("slat", slat_chord, slat_le, slat_angle, 0.004 * h, int(40 * scale)),
        element("main", 1.0, (0.0, 0.0), 0.0, 0.012 * h, int(90 * scale)),
        element("flap", 0.30, (0.97, -0.045), 0.0, 0.006 * h, int(50 * scale)),
    ]
    r = 12.0
    centre = geo.addPoint(0.5, 0, 0)
    far_pts = [geo.addPoint(0.5 + r * math.cos(a), r * math.sin(a), 0, 1.5 * h) for a in (0, math.pi)]
    far = [geo.addCircleArc(far_pts[0], centre, far_pts[1]), geo.addCircleArc(far_pts[1], centre, far_pts[0])]
    loops = [geo.addCurveLoop(far)] + [geo.addCurveLoop(c) for _, c, _ in elements]
    surface = geo.addPlaneSurface(loops)
    geo.synchronize()
    for k, (name, curves, _) in enumerate(elements):
        gmsh.model.addPhysicalGroup(1, curves, 10 + k, name)
    gmsh.model.addPhysicalGroup(1, far, 20, "farfield")
    gmsh.model.addPhysicalGroup(2, [surface], 30, "fluid")

    field = gmsh.model.mesh.field
    bl = field.add("BoundaryLayer")
    field.setNumbers(bl, "CurvesList", [c for _, cs, _ in elements for c in cs])
    field.setNumbers(bl, "FanPointsList", [te for _, _, te in elements])
    field.setNumber(bl, "Size", 4e-4 / scale)
    field.setNumber(bl, "Ratio", 1.2)
    field.setNumber(bl, "NbLayers", 7)
    field.setNumber(bl, "Quads", 1)
    field.setAsBoundaryLayer(bl)
    # Grow the triangles smoothly away from the walls.
    dist = field.add("Distance")
    field.setNumbers(dist, "CurvesList", [c for _, cs, _ in elements for c in cs])
    field.setNumber(dist, "Sampling", 400)
    thr = field.add("Threshold")
    field.setNumber(thr, "InField", dist)
    field.setNumber(thr, "SizeMin", 0.012 * h)
    field.setNumber(thr, "SizeMax", 1.5 * h)
    field.setNumber(thr, "DistMin", 0.02)
    field.setNumber(thr, "DistMax", 8.0)
    field.setAsBackgroundMesh(thr)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 1)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.model.mesh.generate(2)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 1)
    gmsh.write("multielement.msh" if scale == 1 else f"multielement_{scale:g}.msh")
    types, tags, _ = gmsh.model.mesh.getElements(2)
    for t, e in zip(types, tags):
        print(gmsh.model.mesh.getElementProperties(t)[0], len(e))
    gmsh.finalize()


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1.0)
