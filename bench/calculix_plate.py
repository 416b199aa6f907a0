#!/usr/bin/env python3
"""Write the same cantilever brick plate for collar (collar-fem JSON + case) and CalculiX (.inp).

    python3 bench/calculix_plate.py NX NY NZ MODES OUTDIR

Plate 1 m x 1 m x 0.05 m, NX x NY x NZ 8-node bricks (C3D8, full integration), aluminium
(E = 70 GPa, nu = 0.3, rho = 2700 kg/m3), clamped (translations) on the face x = 0. SI units.
"""
import json
import os
import sys

nx, ny, nz, modes = (int(a) for a in sys.argv[1:5])
out = sys.argv[5]
os.makedirs(out, exist_ok=True)
a, b, t = 1.0, 1.0, 0.05
E, NU, RHO = 70e9, 0.3, 2700.0
nid = lambda i, j, k: (k * (ny + 1) + j) * (nx + 1) + i + 1
nodes = [(nid(i, j, k), a * i / nx, b * j / ny, t * k / nz)
         for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]
elems = []
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            bottom = [nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k)]
            top = [nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)]
            elems.append((len(elems) + 1, bottom + top))
fixed = [nid(0, j, k) for k in range(nz + 1) for j in range(ny + 1)]

model = {
    "format": "collar-fem", "version": 1,
    "title": f"cantilever brick plate {nx} x {ny} x {nz}",
    "grids": [{"id": n, "xyz": [x, y, z]} for n, x, y, z in nodes],
    "materials": [{"kind": "isotropic", "id": 1, "youngs_modulus": E, "poisson_ratio": NU, "density": RHO}],
    "hexas": [{"id": e, "grids": g, "material": 1} for e, g in elems],
    "constraints": [{"grids": fixed, "components": "123"}],
}
with open(os.path.join(out, "plate.json"), "w") as f:
    json.dump(model, f)
with open(os.path.join(out, "case.toml"), "w") as f:
    f.write(f'schema_version = 1\ntitle = "brick plate"\n[structure]\nkind = "finite-element"\n'
            f'model = "plate.json"\nmodes = {modes}\n[analysis]\nkind = "modes"\n')
with open(os.path.join(out, "plate.inp"), "w") as f:
    f.write("*NODE, NSET=NALL\n")
    f.writelines(f"{n}, {x!r}, {y!r}, {z!r}\n" for n, x, y, z in nodes)
    f.write("*ELEMENT, TYPE=C3D8, ELSET=EALL\n")
    f.writelines(f"{e}, " + ", ".join(map(str, g)) + "\n" for e, g in elems)
    f.write("*NSET, NSET=FIX\n")
    for i in range(0, len(fixed), 12):
        f.write(", ".join(map(str, fixed[i:i + 12])) + "\n")
    f.write("*BOUNDARY\nFIX, 1, 3\n*MATERIAL, NAME=AL\n*ELASTIC\n"
            f"{E!r}, {NU!r}\n*DENSITY\n{RHO!r}\n*SOLID SECTION, ELSET=EALL, MATERIAL=AL\n"
            f"*STEP\n*FREQUENCY\n{modes}\n*END STEP\n")
print(f"{len(nodes)} nodes, {3 * (len(nodes) - len(fixed))} free DOFs, {len(elems)} elements")
