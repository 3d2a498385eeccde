#!/usr/bin/env bash
# The command line as a user meets it: bad input gives one clear line and a non-zero exit, nothing
# runs; check prints the resolved case; an earlier run's output is not clobbered.
set -u
gransph=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0 passes=0
expect() {  # expect NAME EXIT_CODE REGEX -- command...
  local name=$1 code=$2 regex=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -eq "$code" ] && grep -qE -e "$regex" <<<"$out"; then
    passes=$((passes + 1))
  else
    fails=$((fails + 1)); echo "FAILED: $name (exit $rc, wanted $code; output did not match /$regex/):"; echo "$out" | head -5
  fi
}

printf '[material]\ndensity = "heavy"\n' > "$work/type.toml"
expect "wrong type" 2 "type.toml: \[material\] density: expected number" -- "$gransph" check "$work/type.toml"
printf '[numerics]\nkernal = "wendland_c2"\n' > "$work/unknown.toml"
expect "unknown key" 2 "unknown.toml: \[numerics\] kernal: unknown key \(did you mean 'kernel'\?\)" -- "$gransph" run "$work/unknown.toml" --out "$work/o1"
[ ! -e "$work/o1" ] && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: a bad case created output"; }
printf '\x00\x01\x02binary' > "$work/binary.toml"
expect "binary file" 2 "binary.toml: line 1, column 1: not valid TOML" -- "$gransph" check "$work/binary.toml"
: > "$work/empty.toml"
expect "empty file" 2 "empty.toml: \[material\] density: missing" -- "$gransph" check "$work/empty.toml"
expect "missing file" 2 "nope.toml: cannot read the case file: no such file" -- "$gransph" check "$work/nope.toml"
expect "bad --set" 2 "--set bed.inclination=steep\): \[bed\] inclination: expected number" -- \
  "$gransph" check "$src/cases/inclined_collapse.toml" --set bed.inclination=steep
expect "malformed --set" 2 "expected section.key=value" -- "$gransph" check "$src/cases/inclined_collapse.toml" --set inclination
expect "check prints the resolved case" 0 "^eta_max = [0-9.e+-]+$" -- "$gransph" check "$src/cases/inclined_collapse.toml"
expect "help" 0 "--threads" -- "$gransph" run --help
expect "bad --threads" 2 "--threads: Value 0 not in range" -- "$gransph" run "$src/cases/simple_shear.toml" --threads 0
expect "unknown option" 2 "The following argument was not expected|unknown|not expected" -- "$gransph" run "$src/cases/simple_shear.toml" --thread 2
expect "3D only key in 2D" 2 "\[column\] depth: is for 3D only" -- "$gransph" check "$src/cases/inclined_collapse.toml" --set column.depth=0.05
expect "3D without depth" 2 "\[column\] depth: missing; required when case.dimension = 3" -- "$gransph" check "$src/cases/inclined_collapse.toml" --set case.dimension=3

# A short run, then a second one into the same folder is refused unless --overwrite.
expect "short run" 0 "completed" -- "$gransph" run "$src/cases/simple_shear.toml" --out "$work/run" --set case.end_time=0.0004
expect "no clobber" 2 "holds the output of an earlier run; use --overwrite to replace it" -- "$gransph" run "$src/cases/simple_shear.toml" --out "$work/run" --quiet
expect "overwrite" 0 "" -- "$gransph" run "$src/cases/simple_shear.toml" --out "$work/run" --quiet --overwrite --set case.end_time=0.0004
for f in simple_shear_paraview.py simple_shear.pvd frames/simple_shear_000000.vtu frames/simple_shear_000002.vtu diagnostics.csv shear.csv run.json; do
  [ -s "$work/run/$f" ] && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: missing $f"; }
done
grep -q '"status": "completed"' "$work/run/run.json" && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: run.json status"; }
# The ParaView script beside the run (run in pvpython by the `paraview` test): valid Python that
# names the run and its spacing.
pv=$work/run/simple_shear_paraview.py
python3 -c 'import ast, sys; ast.parse(open(sys.argv[1], encoding="utf-8").read())' "$pv" && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: $pv is not valid Python"; }
grep -q '^NAME = "simple_shear"' "$pv" && grep -q "^SPACING = 0.002  #" "$pv" && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: $pv: name or spacing"; }
ls -a "$work/run" "$work/run/frames" "$work/run/slip" 2>/dev/null | grep -q '\.tmp' && { fails=$((fails + 1)); echo "FAILED: temporary files left"; } || passes=$((passes + 1))

# Slip surfaces: extracted at the end of a run unless case.slip_surfaces = false; gransph slip
# names a folder it cannot use. Not in a build without the renderer's library (GRANSPH_RENDER=OFF,
# the sanitizer build), which has no `gransph slip`.
if "$gransph" --help 2>/dev/null | grep -q "^  slip "; then
  for f in simple_shear_slip.pvd slip/simple_shear_slip_000000.vtp slip/simple_shear_slip_000000.csv; do
    [ -s "$work/run/$f" ] && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: missing $f"; }
  done
  grep -q '"slip_surface"' "$work/run/run.json" && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: run.json slip_surface"; }
  expect "slip again" 0 "^slip simple_shear: 3 frames" -- "$gransph" slip "$work/run"
  expect "slip: no folder" 2 "gransph: error: $work/nope: no such output folder" -- "$gransph" slip "$work/nope"
  mkdir -p "$work/empty"
  expect "slip: not a run" 2 "$work/empty: no .pvd file in this output folder" -- "$gransph" slip "$work/empty"
  expect "slip off" 0 "" -- "$gransph" run "$src/cases/simple_shear.toml" --out "$work/noslip" --quiet --set case.end_time=0.0004 --set case.slip_surfaces=false
  [ ! -e "$work/noslip/slip" ] && [ ! -e "$work/noslip/simple_shear_slip.pvd" ] && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: slip surfaces written with case.slip_surfaces = false"; }
  # The Bui column at 4 mm: the band crosses within 0.08 s and its plane is reported (the angle
  # itself is cases/README.md's finding, not held here).
  expect "slip onset" 0 "onset: t = [0-9.]+ s \(frame [0-9]+\): failure plane at [0-9.]+ deg from the horizontal" -- \
    "$gransph" run "$src/cases/column_collapse_bui2008.toml" --out "$work/bui" --threads 1 \
    --set numerics.particle_spacing=0.004 --set case.end_time=0.08
  # 3D: the channel's column at Δx = 1 cm, 8 particles across (2240 in all, ≈ 6 s to 0.1 s): its
  # iso-surfaces beside the frames (VTP, no CSV) and the onset's plane in run.json. The walls are
  # free-slip (plane strain), so the plane dips downslope: its dip direction within 5° of +x
  # (0.03° measured), its dip from the horizontal the bed's 10° steeper than to the bed.
  expect "slip 3D" 0 "onset: t = [0-9.]+ s \(frame [0-9]+\): failure plane at [0-9.]+ deg from the horizontal \([0-9.]+ to the bed\), dipping towards -?[0-9.]+ deg" -- \
    "$gransph" run "$src/cases/channel_collapse_3d.toml" --out "$work/3d" --threads 2 \
    --set numerics.particle_spacing=0.01 --set column.depth=0.08 --set case.end_time=0.1
  [ -s "$work/3d/channel_collapse_3d_slip.pvd" ] && [ -s "$work/3d/slip/channel_collapse_3d_slip_000005.vtp" ] &&
    [ ! -e "$work/3d/slip/channel_collapse_3d_slip_000005.csv" ] && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: 3D slip files"; }
  python3 -c 'import json, sys
o = json.load(open(sys.argv[1]))["slip_surface"]["onset"]
sys.exit(0 if abs(o["dip_direction_deg"]) < 5 and abs(o["angle_deg"] - o["angle_to_bed_deg"] - 10) < 1 and o["points"] > 0 else 1)' \
    "$work/3d/run.json" && passes=$((passes + 1)) || { fails=$((fails + 1)); echo "FAILED: 3D run.json slip_surface.onset"; }
fi

echo "cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
