#!/usr/bin/env bash
# Lowest modes of a cantilever brick plate (C3D8), collar vs CalculiX, identical mesh, same run:
# wall time of each program end to end (input, assembly, eigensolution, output) and the largest
# relative difference of the frequencies (CalculiX prints 7 significant digits).
#
#   bash bench/modes_vs_calculix.sh [NX NY NZ MODES]     (default: 104 104 2 20 → 98 280 DOFs)
#
# Needs python3 and ccx (Debian: apt-get install calculix-ccx).
set -euo pipefail
cd "$(dirname "$0")/.."
nx=${1:-104}; ny=${2:-104}; nz=${3:-2}; modes=${4:-20}
command -v ccx >/dev/null || { echo "ccx not found: apt-get install calculix-ccx" >&2; exit 1; }
cargo build -q --release -p collar-cli
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 bench/calculix_plate.py "$nx" "$ny" "$nz" "$modes" "$dir"
collar=$PWD/target/release/collar
t0=$(date +%s.%N)
(cd "$dir" && "$collar" run case.toml --out out > collar.log)
t1=$(date +%s.%N)
(cd "$dir" && ccx -i plate > ccx.log 2>&1)
t2=$(date +%s.%N)
python3 - "$dir" "$t0" "$t1" "$t2" "$modes" <<'PY'
import csv, json, sys
d, t0, t1, t2, n = sys.argv[1], *map(float, sys.argv[2:5]), int(sys.argv[5])
mine = [float(r["frequency_hz"]) for r in csv.DictReader(open(f"{d}/out/frequencies.csv"))]
lines = open(f"{d}/plate.dat").read().splitlines()
start = next(i for i, l in enumerate(lines) if "E I G E N V A L U E   O U T P U T" in l)
peer = []
for l in lines[start + 1:]:
    p = l.split()
    if len(p) == 5 and p[0].isdigit():
        peer.append(float(p[3]))
    if len(peer) == n:
        break
diff = max(abs(a / b - 1) for a, b in zip(mine, peer))
dofs = json.load(open(f"{d}/out/summary.json"))["model"]["free_dofs"]
print(json.dumps({"free_dofs": dofs, "modes": n, "collar_s": round(t1 - t0, 3), "calculix_s": round(t2 - t1, 3),
                  "speed_up": round((t2 - t1) / (t1 - t0), 2), "max_relative_frequency_difference": diff,
                  "collar_hz": mine[:4], "calculix_hz": peer[:4]}))
PY
