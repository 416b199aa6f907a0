#!/usr/bin/env python3
"""Write a generic free-free transport-aircraft stick model in collar-fem format (SI units).

    python3 examples/stick-aircraft/generate.py > examples/stick-aircraft/aircraft.json

Fuselage beam along x (0-30 m), wing beams at x = 12 m (semispan 15 m, 25 deg sweep, 5 deg
dihedral), horizontal tail at x = 28 m (semispan 5 m), vertical fin at x = 27 m (height 5 m);
engines (2500 kg each) on rigid pylons (rigid bodies) 2 m ahead of and 1.5 m below the wing at
y = +-5 m; payload and systems as non-structural mass; a cockpit mass with offset. Aluminium.
"""
import json
import math

grids, beams, masses, bodies = [], [], [], []
sections = []


def grid(x, y, z):
    grids.append({"id": len(grids) + 1, "xyz": [round(x, 6), round(y, 6), round(z, 6)]})
    return len(grids)


def section(area, iy, iz, j, nsm):
    sections.append({"id": len(sections) + 1, "material": 1, "area": area, "iy": iy, "iz": iz, "torsion": j,
                     "nonstructural_mass": nsm})
    return len(sections)


def beam(a, b, sec, orientation):
    beams.append({"id": len(beams) + 1, "grids": [a, b], "section": sec, "orientation": orientation})


fus_sec = section(0.02, 0.05, 0.05, 0.08, 400.0)
fus = [grid(3.0 * i, 0.0, 0.0) for i in range(11)]
for a, b in zip(fus, fus[1:]):
    beam(a, b, fus_sec, [0.0, 1.0, 0.0])
wing_root = grid(12.0, 0.0, 0.0)
bodies.append({"id": 1, "independent": fus[4], "dependent": [wing_root], "components": "123456"})
sweep, dihedral = math.radians(25.0), math.radians(5.0)
for side in (-1.0, 1.0):
    prev = wing_root
    for i in range(1, 7):
        s = 15.0 * i / 6
        taper = 1.0 - 0.6 * s / 15.0
        sec = section(0.02 * taper, 3e-3 * taper**3, 2e-2 * taper**3, 2e-3 * taper**3, 300.0 * taper)
        g = grid(12.0 + s * math.tan(sweep), side * s, s * math.tan(dihedral))
        beam(prev, g, sec, [1.0, 0.0, 0.0])
        prev = g
        if i == 2:
            engine = grid(12.0 + s * math.tan(sweep) - 2.0, side * s, s * math.tan(dihedral) - 1.5)
            bodies.append({"id": len(bodies) + 1, "independent": g, "dependent": [engine], "components": "123456"})
            masses.append({"id": 900 + len(masses), "grid": engine, "mass": 2500.0,
                           "inertia": [[400.0, 0, 0], [0, 1500.0, 0], [0, 0, 1500.0]]})
for root_x, semispan, n, vertical in ((28.0, 5.0, 3, False), (27.0, 5.0, 3, True)):
    root = grid(root_x, 0.0, 0.0)
    bodies.append({"id": len(bodies) + 1, "independent": fus[9], "dependent": [root], "components": "123456"})
    sides = (1.0,) if vertical else (-1.0, 1.0)
    for side in sides:
        prev = root
        for i in range(1, n + 1):
            s = semispan * i / n
            sec = section(0.006, 2e-4, 1e-3, 2e-4, 40.0)
            g = grid(root_x + 0.6 * s, 0.0 if vertical else side * s, s if vertical else 0.0)
            beam(prev, g, sec, [1.0, 0.0, 0.0])
            prev = g
masses.append({"id": 950, "grid": fus[0], "mass": 1500.0, "offset": [1.0, 0.0, 0.5],
               "inertia": [[300.0, 0, 0], [0, 300.0, 0], [0, 0, 300.0]]})
model = {
    "format": "collar-fem", "version": 1,
    "title": "generic transport aircraft stick model, free-free",
    "grids": grids,
    "materials": [{"kind": "isotropic", "id": 1, "youngs_modulus": 70e9, "shear_modulus": 27e9, "density": 2800.0}],
    "beam_sections": sections, "beams": beams, "masses": masses, "rigid_bodies": bodies,
}
print(json.dumps(model, indent=1))
