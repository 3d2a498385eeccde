#!/usr/bin/env bash
# Slabs against RCB boxes on 3D cases (docs/scaling.md, "Measured: slabs and RCB in 3D"): for each
# case, decomposition and rank count, two runs from rest of STEPS_SHORT and STEPS_LONG steps;
# prints per rank the owned particles and ghosts as the longer run ends (run.json mpi.particles,
# mpi.ghosts), and the bytes sent per step between the two (mpi.bytes_sent: the halo's forwards,
# the migrations and the re-cuts; the set-up's distribution cancels out).
# Usage: benchmarks/decomposition.sh GRANSPH OUT_DIR [RANKS...]   (default ranks: 4 8)
set -euo pipefail
gransph=$1
out=$2
shift 2
ranks=("$@")
[ $# -gt 0 ] || ranks=(4 8)
src=$(cd "$(dirname "$0")/.." && pwd)
mpirun() { nice -n 15 mpiexec --oversubscribe --allow-run-as-root -n "$@"; }
common=(--threads 1 --quiet --set case.slip_surfaces=false --set case.checkpoint_interval=0)
# name, case file, its settings, the two end times (about 10 and 40 steps)
cases=(
  "channel|$src/cases/channel_collapse_3d.toml|--set numerics.particle_spacing=0.0025|0.0004|0.0016"
  "cylinder|$src/cases/axisymmetric_collapse_3d.toml|--set numerics.particle_spacing=0.0025|0.0004|0.0016"
)
printf '| case | decomposition | ranks | steps | re-cuts | owned per rank | ghosts per rank | ghosts / owned (mean, largest) | bytes per step per rank (mean, largest) |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for entry in "${cases[@]}"; do
  IFS='|' read -r name file set short long <<< "$entry"
  read -ra settings <<< "$set"
  for n in "${ranks[@]}"; do
    for d in slabs rcb; do
      for t in "$short" "$long"; do
        dir=$out/${name}_${d}_${n}_$t
        rm -rf "$dir"
        mpirun "$n" "$gransph" run "$file" --out "$dir" "${common[@]}" "${settings[@]}" \
          --set parallel.decomposition=$d --set case.end_time=$t --set case.output_interval=$t
      done
      python3 - "$name" "$d" "$n" "$out/${name}_${d}_${n}_$short/run.json" "$out/${name}_${d}_${n}_$long/run.json" << 'PY'
import json, sys
name, d, n, a, b = sys.argv[1:]
A, B = json.load(open(a)), json.load(open(b))
own, gh = B["mpi"]["particles"], B["mpi"]["ghosts"]
steps = B["steps"] - A["steps"]
per = [(y - x) / steps for x, y in zip(A["mpi"]["bytes_sent"], B["mpi"]["bytes_sent"])]
share = [g / o for g, o in zip(gh, own)]
print(f"| {name} | {d} | {n} | {A['steps']}, {B['steps']} | {B['mpi']['rebalances']} | "
      f"{' '.join(str(int(o)) for o in own)} | {' '.join(str(int(g)) for g in gh)} | "
      f"{100 * sum(gh) / sum(own):.1f} %, {100 * max(share):.1f} % | {sum(per) / len(per) / 1e6:.2f} MB, {max(per) / 1e6:.2f} MB |")
PY
    done
  done
done
