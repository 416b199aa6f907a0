"""Writes the small Gmsh test meshes of collar-mesh's reader tests.

Run from this folder with the `gmsh` Python package (PyPI, 4.15): `python make_gmsh_meshes.py`.
Files: a unit cube of tetrahedra in MSH 2.2 and 4.1, ASCII and binary (`cube_tet_*.msh`); an
extruded layer of hexahedra and prisms (`layer_mixed_41.msh`); a planar square of triangles and
quadrilaterals (`square_2d_*.msh`).
"""

import gmsh


def cube_tet():
    gmsh.model.add("cube")
    gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
    gmsh.model.occ.synchronize()
    surfaces = gmsh.model.getEntities(2)
    inlet, outlet, walls = [], [], []
    for dim, tag in surfaces:
        x, y, z = gmsh.model.occ.getCenterOfMass(dim, tag)
        if abs(x) < 1e-9:
            inlet.append(tag)
        elif abs(x - 1) < 1e-9:
            outlet.append(tag)
        else:
            walls.append(tag)
    gmsh.model.addPhysicalGroup(2, inlet, 1, "inlet")
    gmsh.model.addPhysicalGroup(2, outlet, 2, "outlet")
    gmsh.model.addPhysicalGroup(2, walls, 3, "walls")
    gmsh.model.addPhysicalGroup(3, [1], 4, "fluid")
    gmsh.option.setNumber("Mesh.MeshSizeMin", 1.0)
    gmsh.option.setNumber("Mesh.MeshSizeMax", 1.0)
    gmsh.model.mesh.generate(3)
    for version, name in [(2.2, "22"), (4.1, "41")]:
        for binary in [0, 1]:
            gmsh.option.setNumber("Mesh.MshFileVersion", version)
            gmsh.option.setNumber("Mesh.Binary", binary)
            gmsh.write(f"cube_tet_{name}_{'bin' if binary else 'ascii'}.msh")


def square_2d(recombine_half=True):
    gmsh.model.add("square")
    s1 = gmsh.model.occ.addRectangle(0, 0, 0, 1, 1)
    s2 = gmsh.model.occ.addRectangle(1, 0, 0, 1, 1)
    gmsh.model.occ.fragment([(2, s1)], [(2, s2)])
    gmsh.model.occ.synchronize()
    left, right, other = [], [], []
    for dim, tag in gmsh.model.getEntities(1):
        x, y, z = gmsh.model.occ.getCenterOfMass(dim, tag)
        if abs(x) < 1e-9:
            left.append(tag)
        elif abs(x - 2) < 1e-9:
            right.append(tag)
        elif abs(x - 1) > 1e-9:
            other.append(tag)
    gmsh.model.addPhysicalGroup(1, left, 11, "left")
    gmsh.model.addPhysicalGroup(1, right, 12, "right")
    gmsh.model.addPhysicalGroup(1, other, 13, "sides")
    gmsh.model.addPhysicalGroup(2, [1, 2], 14, "fluid")
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.5)
    gmsh.model.mesh.setRecombine(2, 2)
    return s1


def write_square():
    square_2d()
    gmsh.model.mesh.generate(2)
    for version, name in [(2.2, "22"), (4.1, "41")]:
        gmsh.option.setNumber("Mesh.MshFileVersion", version)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.write(f"square_2d_{name}.msh")


def layer_mixed():
    gmsh.model.add("layer")
    s1 = gmsh.model.occ.addRectangle(0, 0, 0, 1, 1)
    s2 = gmsh.model.occ.addRectangle(1, 0, 0, 1, 1)
    gmsh.model.occ.fragment([(2, s1)], [(2, s2)])
    gmsh.model.occ.synchronize()
    gmsh.option.setNumber("Mesh.MeshSizeMax", 1.0)
    gmsh.model.mesh.setRecombine(2, 2)
    out = gmsh.model.occ.extrude([(2, 1), (2, 2)], 0, 0, 0.5, numElements=[2], recombine=True)
    gmsh.model.occ.synchronize()
    gmsh.model.mesh.setRecombine(2, 2)
    bottom = [1, 2]
    volumes = [t for d, t in out if d == 3]
    top = [out[i - 1][1] for i, (d, t) in enumerate(out) if d == 3]
    sides = [t for d, t in gmsh.model.getEntities(2) if t not in bottom + top]
    gmsh.model.addPhysicalGroup(2, bottom, 1, "bottom")
    gmsh.model.addPhysicalGroup(2, top, 2, "top")
    gmsh.model.addPhysicalGroup(2, sides, 3, "sides")
    gmsh.model.addPhysicalGroup(3, volumes, 4, "fluid")
    gmsh.model.mesh.generate(3)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    for binary in [0, 1]:
        gmsh.option.setNumber("Mesh.Binary", binary)
        gmsh.write(f"layer_mixed_41_{'bin' if binary else 'ascii'}.msh")


gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
cube_tet()
write_square()
layer_mixed()
gmsh.finalize()
