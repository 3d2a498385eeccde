#!/usr/bin/env bash
# MPI: a small 2D collapse on 2, 3 and 4 ranks (and 2 ranks × 2 threads; in slabs, and on 3 ranks
# in RCB boxes), a coarse 3D channel collapse on 2, 3 and 4 (RCB, the 3D default) and 3 (slabs), and
# a coarse landslide on the real DEM on 2 and 3 (its hazard maps too),
# give the serial run's results bit for bit: diagnostics.csv and deposit_profile.csv
# byte for byte, the pvd listing the frames as .pvtu where the serial one lists .vtu, and every
# frame's merged pieces equal to the serial frame particle by particle (frame_compare); a pvtu series
# renders the serial run's pictures; checkpoints in pieces (a manifest and one file per rank)
# continue on the same and on other rank counts, a damaged piece is refused; a run whose mass
# moves along the bed re-balances its slabs and stays bit-identical; the refusals under mpirun say
# so once and exit 2; a failure stops every rank with the serial run's message.
# Usage: mpi_test.sh GRANSPH SOURCE_DIR MPIEXEC FRAME_COMPARE [PNG_NEAR]  (PNG_NEAR: built with the renderer)
set -euo pipefail
gransph=$1
src=$2
mpiexec=$3
frame_compare=$4
png_near=${5:-}
tmp=$(mktemp -d)
export HWLOC_COMPONENTS=-gl  # the launcher's hwloc: no probing of X displays for GPUs (communicator.cpp)
trap 'rm -rf "$tmp"' EXIT
# CI runs as root in a container; --oversubscribe: more ranks than cores.
mpirun() { "$mpiexec" --oversubscribe --allow-run-as-root -n "$@"; }
case_file=$src/tests/robustness/small_collapse.toml
sets=(--set case.end_time=0.03 --set case.output_interval=0.005 --quiet)
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gransph" run "$case_file" --out "$tmp/serial" --threads 1 "${sets[@]}"
# same_as_serial RUN [SERIAL NAME]: RUN's results are SERIAL's (default: serial, small_collapse).
# RUN's frames may be .vtu (written on one rank) or .pvtu with one piece per rank.
same_as_serial() {
  local run=$1 serial=${2:-serial} name=${3:-small_collapse}
  local r=$tmp/$run s=$tmp/$serial
  for f in $name.pvd diagnostics.csv deposit_profile.csv; do
    [ -f "$r/$f" ] || fail "$run: no $f"
    [ "$f" = "$name.pvd" ] || cmp -s "$s/$f" "$r/$f" || fail "$run: $f differs from the serial run"
  done
  [ "$(sed 's/\.pvtu"/.vtu"/' "$r/$name.pvd")" = "$(cat "$s/$name.pvd")" ] ||
    fail "$run: $name.pvd lists other frames or times than the serial run's"
  local frames=0
  for f in "$s"/frames/*.vtu; do
    local frame
    frame=$(basename "$f" .vtu)
    if [ -f "$r/frames/$frame.pvtu" ]; then
      grep -q "<Piece Source=\"$frame/${frame}_0.vtu\"/>" "$r/frames/$frame.pvtu" || fail "$run: $frame.pvtu lists no piece 0"
      for piece in $(sed -n 's/.*<Piece Source="\([^"]*\)".*/\1/p' "$r/frames/$frame.pvtu"); do
        [ -f "$r/frames/$piece" ] || fail "$run: $frame.pvtu lists $piece, which is not there"
      done
      "$frame_compare" "$f" "$r/frames/$frame.pvtu" || fail "$run: $frame.pvtu differs from the serial $frame.vtu"
    else
      cmp -s "$f" "$r/frames/$frame.vtu" || fail "$run: $frame.vtu differs from the serial run"
    fi
    frames=$((frames + 1))
  done
  [ "$(ls "$r/frames" | grep -c 'vtu$')" = "$frames" ] || fail "$run: frame count"
  # The slip surfaces (2D lines, 3D surfaces), extracted from the frames after the run: the same bytes.
  if [ -d "$s/slip" ]; then
    for f in "$s/slip"/*; do
      cmp -s "$f" "$r/slip/$(basename "$f")" || fail "$run: slip/$(basename "$f") differs from the serial run"
    done
  fi
  [ -z "$(find "$r" -name '.*.tmp*')" ] || fail "$run: temporary files left"
  grep -q '"status": "completed"' "$r/run.json" || fail "$run: run.json not completed"
  echo "ok: $run bit-identical to the serial run ($frames frames)"
}
for n in 2 3 4; do
  mpirun "$n" "$gransph" run "$case_file" --out "$tmp/ranks$n" --threads 1 "${sets[@]}"
  same_as_serial "ranks$n"
done
mpirun 2 "$gransph" run "$case_file" --out "$tmp/hybrid" --threads 2 "${sets[@]}"
same_as_serial hybrid
mpirun 3 "$gransph" run "$case_file" --out "$tmp/rcb3" --threads 1 "${sets[@]}" --set parallel.decomposition=rcb
same_as_serial rcb3

# 3D: a coarse channel collapse (free-slip side walls) in RCB boxes on 2, 3 and 4 ranks, in slabs on 3.
sets3d=(--set numerics.particle_spacing=0.01 --set case.end_time=0.05 --set case.output_interval=0.025 --quiet)
"$gransph" run "$src/cases/channel_collapse_3d.toml" --out "$tmp/serial3d" --threads 1 "${sets3d[@]}"
for n in 2 3 4; do
  mpirun "$n" "$gransph" run "$src/cases/channel_collapse_3d.toml" --out "$tmp/ranks${n}_3d" --threads 1 "${sets3d[@]}"
  grep -q '"decomposition": "rcb"' "$tmp/ranks${n}_3d/run.json" || fail "ranks${n}_3d: not cut by RCB (the 3D default)"
  same_as_serial "ranks${n}_3d" serial3d channel_collapse_3d
done
mpirun 3 "$gransph" run "$src/cases/channel_collapse_3d.toml" --out "$tmp/slabs3_3d" --threads 1 "${sets3d[@]}" \
  --set parallel.decomposition=slabs
same_as_serial slabs3_3d serial3d channel_collapse_3d

# A DEM: the real-DEM case, coarse (260 released particles on 29 k dummies, 2 s), on 2 and 3 ranks:
# its frames, diagnostics.csv, the four hazard maps (byte for byte) and run.json's hazard figures
# are the serial run's (the maps are reduced over the ranks in integers: io/hazard_maps.hpp).
dem_case=$src/cases/terrain/jacksboro_landslide.toml
[ -f "$src/cases/terrain/jacksboro_dem.tif" ] || fail "cases/terrain/jacksboro_dem.tif is missing: scripts/setup.sh makes it"
dem=(--set numerics.particle_spacing=5 --set case.end_time=2 --set case.output_interval=1 --quiet)
"$gransph" run "$dem_case" --out "$tmp/serial_dem" --threads 1 "${dem[@]}"
for n in 2 3; do
  r=$tmp/ranks${n}_dem
  mpirun "$n" "$gransph" run "$dem_case" --out "$r" --threads 1 "${dem[@]}"
  cmp -s "$tmp/serial_dem/diagnostics.csv" "$r/diagnostics.csv" || fail "ranks${n}_dem: diagnostics.csv differs"
  for m in max_flow_height max_speed deposit_depth arrival_time; do
    cmp -s "$tmp/serial_dem/maps/$m.tif" "$r/maps/$m.tif" || fail "ranks${n}_dem: maps/$m.tif differs"
  done
  python3 -c 'import json, sys; a, b = (json.load(open(f))["hazard_maps"] for f in sys.argv[1:]); sys.exit(a != b)' \
    "$tmp/serial_dem/run.json" "$r/run.json" || fail "ranks${n}_dem: run.json's hazard_maps differ"
  frames=0
  for f in "$tmp/serial_dem"/frames/*.vtu; do
    "$frame_compare" "$f" "$r/frames/$(basename "$f" .vtu).pvtu" || fail "ranks${n}_dem: $(basename "$f") differs"
    frames=$((frames + 1))
  done
  echo "ok: ranks${n}_dem bit-identical to the serial DEM run ($frames frames, 4 maps)"
done

# Pieces: one per rank, and the serial run's files stay as they were (one .vtu per frame).
[ "$(ls "$tmp/ranks3/frames/small_collapse_000002")" = "$(printf 'small_collapse_000002_%s.vtu\n' 0 1 2)" ] ||
  fail "ranks3: frame 2 is not 3 pieces"
[ -z "$(ls "$tmp/serial/frames" | grep -v '\.vtu$')" ] || fail "serial: frames/ holds more than .vtu files"
grep -q '"ranks": 3' "$tmp/ranks3/run.json" || fail "ranks3: run.json does not say 3 ranks"
# At the end each rank holds its slab and its ghosts, not the system, and the owned particles are
# the system's (run.json; in this small case the halo is a fifth of a slab, and the dummies are
# half the particles). What the set-up holds is the peak RSS per rank: benchmarks/README.md.
python3 - "$tmp/ranks4/run.json" << 'PY' || fail "ranks4: a rank holds more than its share"
import json, sys
r = json.load(open(sys.argv[1]))
total, mpi = r["material_particles"] + r["boundary_particles"], r["mpi"]
assert sum(mpi["particles"]) == total, (mpi["particles"], total)
held = [int(p + g) for p, g in zip(mpi["particles"], mpi["ghosts"])]
assert max(held) < 0.6 * total, (held, total)
print(f"ok: on 4 ranks each holds {held} of the {total} particles (owned and ghosts)")
PY

# gransph render reads the pvtu series: the pictures of 2 ranks are the serial run's (pixel-near:
# the pieces draw the particles in another order).
if [ -n "$png_near" ]; then
  for run in serial ranks2; do
    "$gransph" render "$tmp/$run" --field speed --size 320x180 > /dev/null || fail "$run: render failed"
  done
  n_png=0
  for p in "$tmp/serial/png/speed"/*.png; do
    q=$tmp/ranks2/png/speed/$(basename "$p")
    [ -f "$q" ] || fail "ranks2: no $(basename "$p")"
    "$png_near" "$p" "$q" || fail "ranks2: $(basename "$p") differs from the serial picture"
    n_png=$((n_png + 1))
  done
  [ "$n_png" -gt 0 ] || fail "serial: no pictures"
  echo "ok: the 2-rank pvtu series renders the serial run's $n_png pictures"
  # gransph report reads the pvtu frames too (the pressure noise is measured on the last frame):
  # the same report but for the run's folder name and its wall time (in the runs table's rows).
  for run in serial ranks2; do
    "$gransph" report "$tmp/$run" --to "$tmp/report_$run" > /dev/null || fail "$run: report failed"
    grep -q 'pressure noise at t = 0.03 s' "$tmp/report_$run/report.md" || fail "$run: the report measured no frame"
  done
  diff <(sed 's#[^ |]*/serial |#RUN |#' "$tmp/report_serial/report.md" | grep -v '| end_time |') \
    <(sed 's#[^ |]*/ranks2 |#RUN |#' "$tmp/report_ranks2/report.md" | grep -v '| end_time |') >&2 ||
    fail "ranks2: its report differs from the serial run's"
  echo "ok: the 2-rank pvtu series gives the serial run's report"
else
  echo "not checked: the pictures of a pvtu series (built without the renderer)"
fi

# Restarts: a run stopped at t = 0.015 s and continued to 0.03 s gives the uninterrupted serial
# run's results: serial then 3 ranks (a serial checkpoint), 2 ranks then serial, 3 ranks then 3
# (the same count; continued in RCB boxes) and 3 then 2 (checkpoints in pieces).
half=(--set case.end_time=0.015 --set case.output_interval=0.005 --quiet)
restart() {  # restart NAME RANKS_FIRST RANKS_THEN [--set KEY=VALUE for the continuation] (1: serial)
  local name=$1 first=$2 then=$3
  shift 3
  if [ "$first" = 1 ]; then "$gransph" run "$case_file" --out "$tmp/$name" --threads 1 "${half[@]}"
  else mpirun "$first" "$gransph" run "$case_file" --out "$tmp/$name" --threads 1 "${half[@]}"; fi
  if [ "$first" != 1 ]; then
    for r in $(seq 0 $((first - 1))); do
      [ -f "$tmp/$name/checkpoint_A.$r.bin" ] || fail "$name: no checkpoint piece checkpoint_A.$r.bin"
    done
    [ "$(head -c 8 "$tmp/$name/checkpoint_A.bin")" = GRSPHMAN ] || fail "$name: checkpoint_A.bin is not a manifest"
  fi
  if [ "$then" = 1 ]; then "$gransph" run "$case_file" --restart "$tmp/$name" --threads 1 "${sets[@]}"
  else mpirun "$then" "$gransph" run "$case_file" --restart "$tmp/$name" --threads 1 "${sets[@]}" "$@"; fi
  same_as_serial "$name"
}
restart restart_a 1 3
restart restart_b 2 1
restart restart_c 3 3 --set parallel.decomposition=rcb  # (in RCB boxes: not part of the case's hash)
restart restart_d 3 2
# (each rank reads only its part of the pieces: of 4 on 1, 2 or 3 ranks, of 2 on 4)
restart restart_e 4 1
restart restart_f 2 4
restart restart_g 4 3
# restart_b ended serially: its newest checkpoints are whole files, and their slots' pieces are gone.
[ -z "$(ls "$tmp/restart_b" | grep 'checkpoint_.\..\.bin')" ] || fail "restart_b: stale checkpoint pieces left"
[ -z "$(ls "$tmp/restart_d" | grep 'checkpoint_.\.2\.bin')" ] || fail "restart_d: the third rank's pieces left"

# A damaged piece: the newest checkpoint is refused, naming the piece, and the run continues from
# the older one — to the same results.
mpirun 2 "$gransph" run "$case_file" --out "$tmp/damaged" --threads 1 "${half[@]}"
newest=$(ls -t "$tmp/damaged"/checkpoint_?.bin | head -1)
piece=${newest%.bin}.1.bin
printf 'X' | dd of="$piece" bs=1 seek=100 conv=notrunc status=none
mpirun 2 "$gransph" run "$case_file" --restart "$tmp/damaged" --threads 1 "${sets[@]}" 2> "$tmp/err" > /dev/null
grep -q "refusing checkpoint $piece: not the piece that the manifest" "$tmp/err" ||
  { cat "$tmp/err" >&2; fail "damaged: the damaged piece was not named"; }
same_as_serial damaged

# A missing piece: the newest checkpoint of 3 ranks without its third piece is refused on 2 ranks,
# naming the piece, and the run continues from the older one; without a piece in either slot the
# restart stops, exit 2, naming both.
mpirun 3 "$gransph" run "$case_file" --out "$tmp/missing" --threads 1 "${half[@]}"
newest=$(ls -t "$tmp/missing"/checkpoint_?.bin | head -1)
# (named now: a copy's times are the copy's, and the restart below rewrites the originals)
older_name=$(basename "$(ls -t "$tmp/missing"/checkpoint_?.bin | tail -1)")
rm "${newest%.bin}.2.bin"
cp -a "$tmp/missing" "$tmp/missing_both"
mpirun 2 "$gransph" run "$case_file" --restart "$tmp/missing" --threads 1 "${sets[@]}" 2> "$tmp/err" > /dev/null
grep -q "refusing checkpoint ${newest%.bin}.2.bin: missing: the piece that the manifest $newest lists" "$tmp/err" ||
  { cat "$tmp/err" >&2; fail "missing: the missing piece was not named"; }
same_as_serial missing
older="$tmp/missing_both/$older_name"
rm "${older%.bin}.1.bin"
set +e
mpirun 2 "$gransph" run "$case_file" --restart "$tmp/missing_both" --threads 1 "${sets[@]}" 2> "$tmp/err" > /dev/null
rc=$?
set -e
[ "$rc" = 2 ] || { cat "$tmp/err" >&2; fail "missing_both: exit $rc, expected 2"; }
[ "$(grep -c '^gransph: error: cannot restart: no usable checkpoint: .*2\.bin: missing: .*1\.bin: missing' "$tmp/err")" = 1 ] &&
  grep -q "$(basename "${older%.bin}").1.bin: missing" "$tmp/err" || { cat "$tmp/err" >&2; fail "missing_both: the pieces were not named"; }
echo "ok: a missing piece is named; the older checkpoint continues, or with none the restart stops"

# SIGTERM to the ranks (as Slurm's scancel sends it) as soon as frame 1 is there: exit 143, run.json
# "interrupted", a checkpoint in pieces; continued on 3 ranks, the uninterrupted serial run's results.
long=(--set case.end_time=0.06 --set case.output_interval=0.005 --quiet)
"$gransph" run "$case_file" --out "$tmp/serial_long" --threads 1 "${long[@]}"
"$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gransph" run "$case_file" --out "$tmp/signalled" --threads 1 \
  "${long[@]}" > /dev/null 2> "$tmp/err" &
launcher=$!  # mpirun itself: the ranks are its children
for _ in $(seq 1 600); do
  [ -e "$tmp/signalled/frames/small_collapse_000001.pvtu" ] && break
  sleep 0.05
done
ranks=$(pgrep -P "$launcher" -x gransph || true)
[ -n "$ranks" ] || fail "signalled: no ranks to signal (the run ended before frame 1 was seen?)"
kill -TERM $ranks
set +e
wait "$launcher"
rc=$?
set -e
[ "$rc" = 143 ] || { cat "$tmp/err" >&2; fail "signalled: exit $rc, expected 143"; }
grep -q '"status": "interrupted"' "$tmp/signalled/run.json" || fail "signalled: run.json does not say interrupted"
[ "$(head -c 8 "$tmp/signalled/checkpoint_B.bin")" = GRSPHMAN ] || fail "signalled: no manifest in checkpoint_B.bin"
mpirun 3 "$gransph" run "$case_file" --restart "$tmp/signalled" --threads 1 "${long[@]}"
same_as_serial signalled serial_long

# Re-balancing: the column on a 30° bed runs out downstream; on 4 ranks the slabs are cut anew as
# the material leaves the upstream ones, and the results stay the serial run's.
moving=(--set bed.inclination=30 --set case.end_time=0.06 --set case.output_interval=0.02 --quiet)
"$gransph" run "$case_file" --out "$tmp/serial_moving" --threads 1 "${moving[@]}"
mpirun 4 "$gransph" run "$case_file" --out "$tmp/moving4" --threads 1 "${moving[@]}"
same_as_serial moving4 serial_moving
rebalances=$(sed -n 's/.*"rebalances": \([0-9]*\).*/\1/p' "$tmp/moving4/run.json")
[ "${rebalances:-0}" -gt 0 ] || fail "moving4: the slabs were never re-balanced (run.json: '${rebalances}')"
echo "ok: 4 ranks re-balanced $rebalances times, bit-identical to the serial run"
mpirun 4 "$gransph" run "$case_file" --out "$tmp/moving4_rcb" --threads 1 "${moving[@]}" --set parallel.decomposition=rcb
same_as_serial moving4_rcb serial_moving
rebalances=$(sed -n 's/.*"rebalances": \([0-9]*\).*/\1/p' "$tmp/moving4_rcb/run.json")
[ "${rebalances:-0}" -gt 0 ] || fail "moving4_rcb: the boxes were never re-balanced (run.json: '${rebalances}')"
echo "ok: 4 ranks in RCB boxes re-balanced $rebalances times, bit-identical to the serial run"

# Refusals: one message (from rank 0), exit 2, on every rank.
expect_refusal() {
  local what=$1
  shift
  set +e
  mpirun 2 "$gransph" "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  set -e
  [ "$rc" = 2 ] || { cat "$tmp/err" >&2; fail "$what: exit $rc, expected 2"; }
  [ "$(grep -c '^gransph: error:' "$tmp/err")" = 1 ] || { cat "$tmp/err" >&2; fail "$what: not one message"; }
  echo "ok: $what refused: $(grep '^gransph: error:' "$tmp/err")"
}
expect_refusal "a folder holding a run" run "$case_file" --out "$tmp/ranks2" "${sets[@]}"
expect_refusal "simple shear" run "$src/cases/simple_shear.toml" --out "$tmp/shear" --quiet

# A piece that cannot be written (rank 1's file of frame 2 is taken by a folder): every rank stops,
# exit 2, one message naming the piece; frame 2 has no pvtu and the pvd lists frames 0 and 1 only.
mkdir -p "$tmp/piece/frames/small_collapse_000002/small_collapse_000002_1.vtu"
set +e
mpirun 2 "$gransph" run "$case_file" --out "$tmp/piece" --threads 1 "${sets[@]}" > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" = 2 ] || { cat "$tmp/err" >&2; fail "piece: exit $rc, expected 2"; }
[ "$(grep -c '^gransph: error: cannot write .*small_collapse_000002_1.vtu: rename failed: Is a directory' "$tmp/err")" = 1 ] ||
  { cat "$tmp/err" >&2; fail "piece: not one message naming the piece and why"; }
[ ! -e "$tmp/piece/frames/small_collapse_000002.pvtu" ] || fail "piece: frame 2 has a pvtu without its pieces"
[ "$(grep -c '<DataSet' "$tmp/piece/small_collapse.pvd")" = 2 ] || fail "piece: the pvd does not list frames 0 and 1 only"
grep -q '"status": "failed: cannot write' "$tmp/piece/run.json" || fail "piece: run.json does not say failed"
echo "ok: a piece rank 1 cannot write stops both ranks with one message, no partial frame"

# A failure on whichever rank owns the particle: every rank stops, exit 3, one message — the serial one.
short=(--set bed.length=0.05 --set bed.inclination=30 --quiet)
set +e
"$gransph" run "$case_file" --out "$tmp/short1" --threads 1 "${short[@]}" 2> "$tmp/err1"
rc1=$?
mpirun 3 "$gransph" run "$case_file" --out "$tmp/short3" --threads 1 "${short[@]}" > /dev/null 2> "$tmp/err3"
rc3=$?
set -e
[ "$rc1" = 3 ] && [ "$rc3" = 3 ] || fail "short bed: exit $rc1 serially, $rc3 on 3 ranks, expected 3"
[ "$(grep -c '^gransph: simulation failed' "$tmp/err3")" = 1 ] || { cat "$tmp/err3" >&2; fail "short bed: not one message"; }
# (the frame kept is a .pvtu on 3 ranks)
[ "$(grep '^gransph:' "$tmp/err3" | sed "s#$tmp/short3##g; s#\.pvtu #.vtu #")" = "$(sed "s#$tmp/short1##g" "$tmp/err1")" ] ||
  fail "short bed: the message differs from the serial one"
grep -q '"status": "failed: at t = ' "$tmp/short3/run.json" || fail "short bed: run.json does not say failed"
echo "ok: a failure on 3 ranks stops all of them with the serial message"
# Resumed from its checkpoint (t = 0.02 s, 3 frames) on 2 ranks, the failed run's later frame 3 goes —
# its pvtu and its pieces' folder, whatever it holds — before it is written anew (and the run fails again).
touch "$tmp/short3/frames/small_collapse_000003/stale"
set +e
mpirun 2 "$gransph" run "$case_file" --restart "$tmp/short3" --threads 1 "${short[@]}" --set numerics.cfl=0.2 \
  > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" = 3 ] || { cat "$tmp/err" >&2; fail "short bed resumed: exit $rc, expected 3"; }
[ ! -e "$tmp/short3/frames/small_collapse_000003/stale" ] || fail "short bed resumed: the stale frame 3 was kept"
[ "$(ls "$tmp/short3/frames/small_collapse_000003")" = "$(printf 'small_collapse_000003_%s.vtu\n' 0 1)" ] ||
  fail "short bed resumed: frame 3 is not the 2 pieces of the resumed run"
echo "ok: a resumed run removes the frames after its checkpoint (pvtu and pieces) and writes them anew"
