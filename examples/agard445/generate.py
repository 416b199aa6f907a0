#!/usr/bin/env python3
"""Write the AGARD 445.6 weakened wing (model 3) as an orthotropic plate in collar-fem format.

    python3 examples/agard445/generate.py NC NS > wing.json

Planform (Yates, AGARD R-765 / NASA TM-100492): root chord 0.5587 m, tip chord 0.3682 m,
semispan 0.762 m, tip leading edge 0.8094 m (31.866 in) aft of the root's. NC x NS quadrilateral
MITC4 shells, clamped along the root. Each element's thickness is the NACA 65A004 thickness at its
centroid (the NACA 65A010 half-thickness ordinates of Abbott & von Doenhoff, Theory of Wing
Sections, scaled by 0.4). Material (Kolonay 1996): E1 = 3.1511 GPa along the mid-chord line,
E2 = 0.4162 GPa, G12 = 0.4392 GPa, transverse shear G1z = G13 = 0.4392 GPa and G2z = G23 = 0.1 GPa,
nu12 = 0.31, rho = 381.98 kg/m3. SI units.
"""
import json
import sys

# NACA 65A010 half-thickness y_t/c in % of chord at x/c in %.
X = [0, 0.5, 0.75, 1.25, 2.5, 5, 7.5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100]
Y = [0, 0.765, 0.928, 1.183, 1.623, 2.182, 2.650, 3.040, 3.658, 4.127, 4.483, 4.742, 4.912, 4.995, 4.983,
     4.863, 4.632, 4.304, 3.899, 3.432, 2.912, 2.352, 1.771, 1.188, 0.604, 0.021]

ROOT, TIP, SPAN, TIP_LE = 0.5587, 0.3682, 0.762, 0.8094


def thickness_ratio(xc):
    """Full thickness / chord of the NACA 65A004 at x/c (0–1)."""
    x = 100.0 * min(max(xc, 0.0), 1.0)
    for i in range(len(X) - 1):
        if X[i] <= x <= X[i + 1]:
            y = Y[i] + (Y[i + 1] - Y[i]) * (x - X[i]) / (X[i + 1] - X[i])
            return 2.0 * 0.4 * y / 100.0
    return 0.0


def point(xi, eta):
    le = TIP_LE * eta
    chord = ROOT + (TIP - ROOT) * eta
    return [le + xi * chord, SPAN * eta, 0.0]


def main():
    nc, ns = (int(a) for a in sys.argv[1:3]) if len(sys.argv) >= 3 else (16, 16)
    gid = lambda i, j: j * (nc + 1) + i + 1
    grids = [{"id": gid(i, j), "xyz": point(i / nc, j / ns)} for j in range(ns + 1) for i in range(nc + 1)]
    mid_root, mid_tip = point(0.5, 0.0), point(0.5, 1.0)
    direction = [mid_tip[0] - mid_root[0], mid_tip[1] - mid_root[1], 0.0]
    quads = []
    for j in range(ns):
        for i in range(nc):
            xi, eta = (i + 0.5) / nc, (j + 0.5) / ns
            chord = ROOT + (TIP - ROOT) * eta
            quads.append({
                "id": len(quads) + 1,
                "grids": [gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1)],
                "shell": 1,
                "thickness": round(thickness_ratio(xi) * chord, 9),
            })
    model = {
        "format": "collar-fem",
        "version": 1,
        "title": f"AGARD 445.6 weakened wing, orthotropic plate, {nc} x {ns} MITC4",
        "grids": grids,
        "materials": [{
            "kind": "orthotropic", "id": 1, "e1": 3.1511e9, "e2": 0.4162e9, "nu12": 0.31,
            "g12": 0.4392e9, "g1z": 0.4392e9, "g2z": 0.1e9, "density": 381.98,
        }],
        "shells": [{"id": 1, "material": 1, "thickness": 0.01, "material_direction": direction}],
        "quads": quads,
        "constraints": [{"grids": [gid(i, 0) for i in range(nc + 1)], "components": "123456"}],
    }
    json.dump(model, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
