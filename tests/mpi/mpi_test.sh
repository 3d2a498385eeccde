#!/usr/bin/env bash
# MPI: a small 2D collapse on 2, 3 and 4 ranks (and 2 ranks × 2 threads), and a coarse 3D channel
# collapse on 3, write the very files the serial run writes — frames, pvd, diagnostics.csv,
# deposit_profile.csv — byte for byte; the refusals under mpirun say so once and exit 2; a failure
# stops every rank with the serial run's message; restarts across rank counts continue bit-identically.
# Usage: mpi_test.sh GRANSPH SOURCE_DIR MPIEXEC
set -euo pipefail
gransph=$1
src=$2
mpiexec=$3
tmp=$(mktemp -d)
export HWLOC_COMPONENTS=-gl  # the launcher's hwloc: no probing of X displays for GPUs (communicator.cpp)
trap 'rm -rf "$tmp"' EXIT
# CI runs as root in a container; --oversubscribe: more ranks than cores.
mpirun() { "$mpiexec" --oversubscribe --allow-run-as-root -n "$@"; }
case_file=$src/tests/robustness/small_collapse.toml
sets=(--set case.end_time=0.03 --set case.output_interval=0.005 --quiet)
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gransph" run "$case_file" --out "$tmp/serial" --threads 1 "${sets[@]}"
# same_as_serial RUN [SERIAL NAME]: RUN's files are SERIAL's (default: serial, small_collapse)
same_as_serial() {
  local run=$1 serial=${2:-serial} name=${3:-small_collapse}
  for f in $name.pvd diagnostics.csv deposit_profile.csv frames/${name}_000000.vtu; do
    [ -f "$tmp/$run/$f" ] || fail "$run: no $f"
  done
  (cd "$tmp/$serial" && for f in $name.pvd diagnostics.csv deposit_profile.csv frames/*.vtu; do
     cmp -s "$f" "$tmp/$run/$f" || fail "$run: $f differs from the serial run"
   done)
  [ "$(ls "$tmp/$run/frames" | wc -l)" = "$(ls "$tmp/$serial/frames" | wc -l)" ] || fail "$run: frame count"
  grep -q '"status": "completed"' "$tmp/$run/run.json" || fail "$run: run.json not completed"
  echo "ok: $run bit-identical to the serial run"
}
for n in 2 3 4; do
  mpirun "$n" "$gransph" run "$case_file" --out "$tmp/ranks$n" --threads 1 "${sets[@]}"
  same_as_serial "ranks$n"
done
mpirun 2 "$gransph" run "$case_file" --out "$tmp/hybrid" --threads 2 "${sets[@]}"
same_as_serial hybrid

# 3D: a coarse channel collapse (free-slip side walls) on 3 ranks.
sets3d=(--set numerics.particle_spacing=0.01 --set case.end_time=0.05 --set case.output_interval=0.025 --quiet)
"$gransph" run "$src/cases/channel_collapse_3d.toml" --out "$tmp/serial3d" --threads 1 "${sets3d[@]}"
mpirun 3 "$gransph" run "$src/cases/channel_collapse_3d.toml" --out "$tmp/ranks3_3d" --threads 1 "${sets3d[@]}"
same_as_serial ranks3_3d serial3d channel_collapse_3d

# Restarts: a run stopped at t = 0.015 s and continued to 0.03 s — serial then 3 ranks, 2 ranks then
# serial — gives the uninterrupted serial run's files (the checkpoints are the serial ones).
half=(--set case.end_time=0.015 --set case.output_interval=0.005 --quiet)
"$gransph" run "$case_file" --out "$tmp/restart_a" --threads 1 "${half[@]}"
mpirun 3 "$gransph" run "$case_file" --restart "$tmp/restart_a" --threads 1 "${sets[@]}"
same_as_serial restart_a
mpirun 2 "$gransph" run "$case_file" --out "$tmp/restart_b" --threads 1 "${half[@]}"
"$gransph" run "$case_file" --restart "$tmp/restart_b" --threads 1 "${sets[@]}"
same_as_serial restart_b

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
[ "$(grep '^gransph:' "$tmp/err3" | sed "s#$tmp/short3##g")" = "$(sed "s#$tmp/short1##g" "$tmp/err1")" ] ||
  fail "short bed: the message differs from the serial one"
grep -q '"status": "failed: at t = ' "$tmp/short3/run.json" || fail "short bed: run.json does not say failed"
echo "ok: a failure on 3 ranks stops all of them with the serial message"
