#!/usr/bin/env bash
# Interrupted runs, restarts, blow-ups and output faults as the user meets them (issue 5):
# a run stopped by SIGINT and restarted equals the uninterrupted one frame by frame; a second
# signal exits at once leaving every finished frame intact; SIGTERM; a DEM run's hazard maps
# continue across a restart; a damaged checkpoint is
# refused and the older one used; unwritable and full output folders give one clear line.
set -u
gransph=$1
src=$2
case_file=$src/tests/robustness/small_collapse.toml
work=$(mktemp -d)
mounted=""
cleanup() { [ -n "$mounted" ] && umount "$mounted" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fails=0 passes=0
pass() { passes=$((passes + 1)); }
fail() { fails=$((fails + 1)); echo "FAILED: $*"; }
expect() {  # expect NAME EXIT_CODE REGEX -- command...
  local name=$1 code=$2 regex=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -eq "$code" ] && grep -qE -e "$regex" <<<"$out"; then pass
  else fail "$name (exit $rc, wanted $code; output did not match /$regex/):"; echo "$out" | head -5; fi
}
run() { "$gransph" run "$case_file" --threads 1 --quiet "$@"; }
# Starts a run in the background, waits for frame $1 to appear, sends signal $2 (and $3...).
interrupt_at_frame() {
  local frame=$1 dir=$2; shift 2
  "$gransph" run "$case_file" --threads 1 --quiet --out "$dir" > "$dir.log" 2>&1 &
  local pid=$! waited=0
  while [ ! -e "$dir/frames/small_collapse_$(printf %06d "$frame").vtu" ] && kill -0 "$pid" 2>/dev/null; do
    sleep 0.02; waited=$((waited + 1)); [ "$waited" -gt 3000 ] && break
  done
  for sig in "$@"; do kill -s "$sig" "$pid" 2>/dev/null; done
  wait "$pid"
}
same_output() {  # same_output A B: every frame, the pvd and the tables byte for byte
  local a=$1 b=$2 f ok=1
  for f in small_collapse.pvd diagnostics.csv deposit_profile.csv $(cd "$a" && ls frames/*.vtu); do
    cmp -s "$a/$f" "$b/$f" || { ok=0; echo "  differs: $f"; }
  done
  [ "$(ls "$a/frames" | wc -l)" -eq "$(ls "$b/frames" | wc -l)" ] || { ok=0; echo "  frame counts differ"; }
  [ $ok -eq 1 ]
}

# The reference: uninterrupted.
expect "uninterrupted run" 0 "" -- run --out "$work/full"

# SIGINT after two frames: exit 130, run.json "interrupted", a checkpoint; --restart completes it
# and the result equals the uninterrupted run.
interrupt_at_frame 2 "$work/int" INT; rc=$?
[ $rc -eq 130 ] && pass || fail "SIGINT exit code $rc, wanted 130"; cat "$work/int.log" | head -3
grep -q '"status": "interrupted"' "$work/int/run.json" && pass || fail "run.json status after SIGINT"
grep -qE "interrupted by SIGINT at t = .*--restart" "$work/int.log" && pass || fail "SIGINT message"
ls "$work/int/frames" | grep -q '\.tmp' && fail "temporary files after SIGINT" || pass
[ -s "$work/int/small_collapse_paraview.py" ] && pass || fail "no ParaView script after SIGINT"
echo "# edited by the user" >> "$work/int/small_collapse_paraview.py"
expect "restart after SIGINT" 0 "" -- run --restart "$work/int"
[ "$(tail -1 "$work/int/small_collapse_paraview.py")" = "# edited by the user" ] && pass || fail "the restart rewrote the ParaView script"
same_output "$work/full" "$work/int" && pass || fail "restarted run differs from the uninterrupted one"
grep -q '"restarts": 1' "$work/int/run.json" && pass || fail "run.json restarts"
expect "restart of a finished run" 2 "nothing to restart: the run in .* already finished" -- run --restart "$work/int"
expect "no clobber of a checkpointed run" 2 "holds the output of an earlier run; use --overwrite to replace it, --restart" -- run --out "$work/int"

# SIGTERM: exit 143, then restart.
interrupt_at_frame 3 "$work/term" TERM; rc=$?
[ $rc -eq 143 ] && pass || fail "SIGTERM exit code $rc, wanted 143"
grep -q '"stop_reason": "SIGTERM"' "$work/term/run.json" && pass || fail "run.json stop_reason SIGTERM"

# A second signal exits at once; every frame on disk is complete and --restart still works.
interrupt_at_frame 2 "$work/twice" INT INT; rc=$?
[ $rc -eq 130 ] && pass || fail "double SIGINT exit code $rc, wanted 130"
for f in "$work/twice"/frames/*.vtu; do tail -c 20 "$f" | grep -q '</VTKFile>' || fail "incomplete frame $f"; done
expect "restart after a double SIGINT" 0 "" -- run --restart "$work/twice"
same_output "$work/full" "$work/twice" && pass || fail "restart after double SIGINT differs"

# A damaged newest checkpoint is refused, naming it; the older one is used.
interrupt_at_frame 4 "$work/bad" INT
newest=$(ls -t "$work/bad"/checkpoint_*.bin | head -1)
printf 'XXXX' | dd of="$newest" bs=1 seek=2000 conv=notrunc 2>/dev/null
expect "damaged checkpoint refused" 0 "warning: refusing checkpoint .*$(basename "$newest"): damaged: checksum mismatch; using .*checkpoint_.\.bin" -- \
  "$gransph" run "$case_file" --threads 1 --restart "$work/bad"
same_output "$work/full" "$work/bad" && pass || fail "restart from the older checkpoint differs"
printf 'not a checkpoint' > "$work/bad/checkpoint_A.bin"; printf 'GRSPHCKP' > "$work/bad/checkpoint_B.bin"
expect "no usable checkpoint" 2 "cannot restart: no usable checkpoint: .*checkpoint_A.bin: not a gransph checkpoint .*checkpoint_B.bin" -- \
  run --restart "$work/bad" --set case.end_time=0.1
expect "restart with another case" 2 "written for a different case" -- run --restart "$work/full" --set material.friction_angle=25 --set case.end_time=0.1
expect "restart of nothing" 2 "cannot restart: .*/nowhere is not a folder" -- run --restart "$work/nowhere"
expect "restart and --overwrite" 2 "give one" -- run --restart "$work/full" --overwrite

# On a DEM the hazard maps are part of the checkpoint: a run interrupted after two frames and
# restarted gives the uninterrupted run's frames, maps (byte for byte) and hazard figures.
dem_case=$src/cases/terrain/jacksboro_landslide.toml
if [ -f "$src/cases/terrain/jacksboro_dem.tif" ]; then
  dem=(--threads 1 --quiet --set numerics.particle_spacing=5 --set case.end_time=2 --set case.output_interval=0.5)
  expect "uninterrupted DEM run" 0 "" -- "$gransph" run "$dem_case" --out "$work/dem_full" "${dem[@]}"
  "$gransph" run "$dem_case" --out "$work/dem_int" "${dem[@]}" > "$work/dem_int.log" 2>&1 &
  pid=$! waited=0
  while [ ! -e "$work/dem_int/frames/jacksboro_landslide_000002.vtu" ] && kill -0 "$pid" 2>/dev/null; do
    sleep 0.02; waited=$((waited + 1)); [ "$waited" -gt 3000 ] && break
  done
  kill -s INT "$pid" 2>/dev/null; wait "$pid"; rc=$?
  [ "$rc" -eq 130 ] && pass || fail "DEM run: SIGINT exit $rc"
  expect "DEM restart" 0 "" -- "$gransph" run "$dem_case" --restart "$work/dem_int" "${dem[@]}"
  ok=1
  for f in diagnostics.csv maps/max_flow_height.tif maps/max_speed.tif maps/deposit_depth.tif maps/arrival_time.tif \
           $(cd "$work/dem_full" && ls frames/*.vtu); do
    cmp -s "$work/dem_full/$f" "$work/dem_int/$f" || { ok=0; echo "  differs: $f"; }
  done
  python3 -c 'import json, sys; a, b = (json.load(open(f))["hazard_maps"] for f in sys.argv[1:]); sys.exit(a != b)' \
    "$work/dem_full/run.json" "$work/dem_int/run.json" || { ok=0; echo "  differs: run.json hazard_maps"; }
  [ $ok -eq 1 ] && pass || fail "the restarted DEM run differs from the uninterrupted one"
else
  fail "cases/terrain/jacksboro_dem.tif is missing: scripts/setup.sh makes it"
fi

# Blow-ups: exit 3, the quantity, particle, time and cause; the last good frame and a checkpoint kept.
expect "unstable case" 3 "simulation failed: at t = .* s \(step [0-9]+\): the time step collapsed .* particle [0-9]+ has acceleration .*likely cause: .*kept: the last good frame frames/small_collapse_000000.vtu .*checkpoint_A.bin" -- \
  run --out "$work/unstable" --set numerics.diffusion=artificial_viscosity --set numerics.av_alpha=10 --set numerics.av_beta=10 --set numerics.cfl=1 --set numerics.cfl_force=1
grep -q '"status": "failed: at t = ' "$work/unstable/run.json" && pass || fail "run.json status of the unstable run"
# ... and the remedy it names works on that run: --restart with smaller time-step factors.
expect "restart of the blown-up run with a smaller cfl" 0 "" -- \
  run --restart "$work/unstable" --set numerics.diffusion=artificial_viscosity --set numerics.av_alpha=10 --set numerics.av_beta=10 \
  --set numerics.cfl=0.2
grep -q '"status": "completed"' "$work/unstable/run.json" && pass || fail "run.json status after the restart with a smaller cfl"
expect "short bed" 3 "particle [0-9]+ has passed the end of the bed .*likely cause: the bed is too short .*kept: the last good frame" -- \
  run --out "$work/short" --set bed.length=0.05 --set bed.inclination=30

# Output folders that cannot be written.
expect "output under a file" 2 "cannot create the output folder /etc/passwd/x/frames: Not a directory" -- run --out /etc/passwd/x
expect "output under /proc" 2 "cannot create the output folder /proc/gransph-test/frames" -- run --out /proc/gransph-test
# A full disk: a 200 kB tmpfs (root only; skipped where mounting is not allowed).
mkdir -p "$work/tiny"
if mount -t tmpfs -o size=200k tmpfs "$work/tiny" 2>/dev/null; then
  mounted=$work/tiny
  expect "full disk" 2 "cannot write .*: no space left on the device|No space left on device" -- run --out "$work/tiny/o"
  grep -q '"status": "failed: cannot write' "$work/tiny/o/run.json" && pass || fail "run.json after a full disk"
  umount "$work/tiny" && mounted=""
else
  echo "skipped: full-disk test (cannot mount a tmpfs here)"
fi

echo "robustness_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
