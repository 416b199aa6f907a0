"""Writes the tetrahedral wing meshes of collar-mesh's deformation tests.

Run from this folder with the `gmsh` Python package (PyPI, 4.15):
`python generate.py [SCALE]` (default 1 writes `wing.msh`; SCALE > 1 refines and writes
`wing_SCALE.msh`, e.g. `python generate.py 2` for the ignored test's finer mesh).

A rectangular wing of NACA 0012 sections (chord 1 m, closed trailing edge), semispan 3 m from the
symmetry plane y = 0, flat tip; leading edge on the y axis. Far field: the box
x in [-6, 7], y in [0, 7], z in [-6, 6]. Tetrahedra, size 0.08 m (/SCALE) on the wing growing
to 2 m (/SCALE) at the far field. Physical surfaces `wing` (incl. tip), `symmetry` (y = 0 outside
the wing), `farfield`. MSH 4.1 binary.
"""

import math
import sys

import gmsh


def naca0012(n):
    xs = [0.5 * (1 - math.cos(math.pi * i / n)) for i in range(n + 1)]
    yt = [0.6 * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4) for x in xs]
    upper = [(x, t) for x, t in zip(reversed(xs), reversed(yt))]
    lower = [(x, -t) for x, t in zip(xs[1:-1], yt[1:-1])]
    return upper, lower


def main(scale):
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("wing")
    occ = gmsh.model.occ
    b = 3.0
    upper, lower = naca0012(60)
    # Section in the xz plane at y = 0.
    up = [occ.addPoint(x, 0, z) for x, z in upper]
    lo = [occ.addPoint(x, 0, z) for x, z in lower] + [up[0]]
    c1 = occ.addSpline(up)
    c2 = occ.addSpline([up[-1]] + lo)
    loop = occ.addCurveLoop([c1, c2])
    section = occ.addPlaneSurface([loop])
    wing = occ.extrude([(2, section)], 0, b, 0)
    wing_vol = [t for d, t in wing if d == 3]
    box = occ.addBox(-6, 0, -6, 13, 7, 12)
    fluid, _ = occ.cut([(3, box)], [(3, v) for v in wing_vol])
    occ.synchronize()
    wall, sym, far = [], [], []
    for d, t in gmsh.model.getBoundary(fluid, oriented=False):
        x0, y0, z0, x1, y1, z1 = gmsh.model.getBoundingBox(d, t)
        if y1 < 1e-6:
            sym.append(t)
        elif x0 > -1e-3 and x1 < 1.0 + 1e-3 and y1 < b + 1e-6 and abs(z0) < 0.1 and abs(z1) < 0.1:
            wall.append(t)
        else:
            far.append(t)
    gmsh.model.addPhysicalGroup(2, wall, 1, "wing")
    gmsh.model.addPhysicalGroup(2, sym, 2, "symmetry")
    gmsh.model.addPhysicalGroup(2, far, 3, "farfield")
    gmsh.model.addPhysicalGroup(3, [t for _, t in fluid], 4, "fluid")
    field = gmsh.model.mesh.field
    dist = field.add("Distance")
    field.setNumbers(dist, "SurfacesList", wall)
    field.setNumber(dist, "Sampling", 60)
    thr = field.add("Threshold")
    field.setNumber(thr, "InField", dist)
    field.setNumber(thr, "SizeMin", 0.08 / scale)
    field.setNumber(thr, "SizeMax", 2.0 / scale)
    field.setNumber(thr, "DistMin", 0.05)
    field.setNumber(thr, "DistMax", 5.0)
    field.setAsBackgroundMesh(thr)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.Algorithm3D", 10)
    gmsh.option.setNumber("Mesh.Optimize", 1)
    gmsh.model.mesh.generate(3)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 1)
    gmsh.write("wing.msh" if scale == 1 else f"wing_{scale:g}.msh")
    types, tags, _ = gmsh.model.mesh.getElements(3)
    print("tetrahedra", sum(len(t) for t in tags), "wall surfaces", wall, "symmetry", sym)
    gmsh.finalize()


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1.0)
