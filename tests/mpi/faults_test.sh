#!/usr/bin/env bash
# Faults on 3 ranks stop every rank cleanly: one rank killed (SIGKILL) mid-run, one rank that alone
# cannot write a file, the disk full, SIGINT to mpirun. Each must end within a wall-clock limit (a
# hang fails the test), with a non-zero exit, one message from gransph naming the last good frame
# and checkpoint, both of which must be there and whole (the checkpoint continues the run), and no
# rank left behind.
# Usage: faults_test.sh GRANSPH SOURCE_DIR MPIEXEC
set -euo pipefail
gransph=$1
src=$2
mpiexec=$3
tmp=$(mktemp -d)
mounted=""
export HWLOC_COMPONENTS=-gl  # the launcher's hwloc: no probing of X displays for GPUs (communicator.cpp)
cleanup() {
  [ -z "$mounted" ] || umount "$mounted" 2> /dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
limit=60  # seconds a faulty run may take to stop every rank
case_file=$src/tests/robustness/small_collapse.toml
# Long enough that a fault lands mid-run (about 0.6 s of simulated time per 10 s of wall on 3 ranks).
long=(--set case.end_time=5 --set case.output_interval=0.005 --set case.checkpoint_interval=0.01 --quiet)
fail() {
  echo "FAIL: $*" >&2
  [ ! -f "$tmp/err" ] || sed 's/^/  stderr: /' "$tmp/err" >&2
  exit 1
}

# start NAME [ARGS…]: mpirun -n 3 under `timeout` in the background; sets $watch (timeout's pid).
start() {
  local name=$1
  shift
  timeout --kill-after=5 "$limit" "$mpiexec" --oversubscribe --allow-run-as-root -n 3 "$gransph" run "$case_file" \
    --out "$tmp/$name" --threads 1 "$@" > "$tmp/out" 2> "$tmp/err" &
  watch=$!
  started=$SECONDS
}
# launcher_ranks: the pids of mpirun (under $watch) and of its 3 ranks.
launcher() { pgrep -P "$watch" -x "$(basename "$mpiexec")" || pgrep -P "$watch" | head -1; }
ranks_of() { pgrep -P "$1" -x gransph || true; }
rank_pid() {  # rank_pid LAUNCHER R: the pid of rank R
  local p
  for p in $(ranks_of "$1"); do
    tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && { echo "$p"; return; }
  done
}
# wait_for FILE: until it exists (or the limit passes).
wait_for() {
  for _ in $(seq 1 $((limit * 20))); do
    [ -e "$1" ] && return 0
    sleep 0.05
  done
  fail "waited $limit s for $1"
}
# finish NAME: waits for the run; sets $rc; fails on a hang (timeout stopped it) or a zero exit.
finish() {
  local name=$1
  set +e
  wait "$watch"
  rc=$?
  set -e
  [ $((SECONDS - started)) -lt "$limit" ] || fail "$name: still running after $limit s (a hang; exit $rc)"
  [ "$rc" != 0 ] || fail "$name: exit 0"
  echo "ok: $name: every rank stopped, exit $rc, $((SECONDS - started)) s after the start"
}
# no_rank_left PIDS…: every pid gone within 5 s of mpirun's exit.
no_rank_left() {
  local p
  for _ in $(seq 1 50); do
    local left=""
    for p in "$@"; do kill -0 "$p" 2> /dev/null && left="$left $p"; done
    [ -z "$left" ] && return 0
    sleep 0.1
  done
  fail "ranks left running after mpirun exited:$left"
}
# kept_named NAME: exactly one "gransph:" message, naming the last good frame and checkpoint; both are
# there (the frame's pvtu and its pieces, the checkpoint's manifest). Sets $frame, $checkpoint, $t_ck.
kept_named() {
  local name=$1 dir=$tmp/$1
  [ "$(grep -c '^gransph:' "$tmp/err")" = 1 ] || fail "$name: not one message from gransph"
  local line
  line=$(grep '^gransph:' "$tmp/err")
  frame=$(sed -n 's/.*kept: the last good frame \(frames\/[^ ]*\.pvtu\) (t = .*/\1/p' <<< "$line")
  checkpoint=$(sed -n 's/.* and the checkpoint \([^ ]*\) (t = \([^ ]*\) s).*/\1/p' <<< "$line")
  t_ck=$(sed -n 's/.* and the checkpoint [^ ]* (t = \([^ ]*\) s).*/\1/p' <<< "$line")
  [ -n "$frame" ] && [ -n "$checkpoint" ] || fail "$name: the message names no frame and checkpoint: $line"
  [ -f "$dir/$frame" ] || fail "$name: the frame named, $frame, is not there"
  for piece in $(sed -n 's/.*<Piece Source="\([^"]*\)".*/\1/p' "$dir/$frame"); do
    [ -s "$dir/frames/$piece" ] || fail "$name: $frame lists $piece, which is not there"
  done
  [ "$(head -c 8 "$checkpoint")" = GRSPHMAN ] || fail "$name: the checkpoint named, $checkpoint, is no manifest"
  grep -q "<DataSet timestep=.*file=\"$frame\"" "$dir/small_collapse.pvd" || fail "$name: the pvd does not list $frame"
  echo "ok: $name: one message: $line"
}
# continues NAME: the run continues from the checkpoint named, on 2 ranks, to 0.01 s after it — after
# the newest checkpoint, which run.json records: a run stopped by a signal may write one more after
# the message (then a restart to 0.01 s after the named one would start past its end).
continues() {
  local name=$1 end t_last
  t_last=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1])).get("checkpoint", {}).get("time", 0))' \
    "$tmp/$name/run.json")
  end=$(awk -v t="$t_ck" -v u="$t_last" 'BEGIN { printf "%.4f", (u > t ? u : t) + 0.01 }')
  timeout "$limit" "$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gransph" run "$case_file" --restart "$tmp/$name" \
    --threads 1 "${long[@]}" --set case.end_time="$end" > /dev/null 2> "$tmp/err" || fail "$name: its checkpoint does not continue"
  grep -q '"status": "completed"' "$tmp/$name/run.json" || fail "$name: the continued run did not complete"
  echo "ok: $name: continued on 2 ranks from the checkpoint named (t = $t_ck s)"
}

# 1. Rank 1 killed (SIGKILL) once frame 20 is there: mpirun stops the others (SIGTERM, then SIGKILL);
#    rank 0 names what is kept as the SIGTERM reaches it.
start killed "${long[@]}"
wait_for "$tmp/killed/frames/small_collapse_000020.pvtu"
l=$(launcher)
pids=$(ranks_of "$l")
victim=$(rank_pid "$l" 1)
[ -n "$victim" ] || fail "killed: no rank 1 found"
kill -KILL "$victim"
finish killed
no_rank_left $pids
kept_named killed
continues killed

# 2. Rank 2 alone cannot write its piece of the second checkpoint (its name is taken by a folder):
#    every rank stops with one message, exit 2; the first checkpoint and the frames before are kept.
mkdir -p "$tmp/alone/checkpoint_B.2.bin"
start alone "${long[@]}"
l=""
for _ in $(seq 1 100); do l=$(launcher) && [ -n "$(ranks_of "$l")" ] && break; sleep 0.05; done
pids=$(ranks_of "$l")
finish alone
[ "$rc" = 2 ] || fail "alone: exit $rc, expected 2"
no_rank_left $pids
grep -q '^gransph: error: cannot write .*checkpoint_B\.2\.bin' "$tmp/err" || fail "alone: the file is not named"
kept_named alone
[ "$(basename "$checkpoint")" = checkpoint_A.bin ] || fail "alone: kept $checkpoint, expected checkpoint_A.bin"
grep -q '"status": "failed: cannot write' "$tmp/alone/run.json" || fail "alone: run.json does not say failed"

# 3. The disk full: the output folder on a 1 MB tmpfs fills after a few frames (root only: mount).
mkdir -p "$tmp/full"
if mount -t tmpfs -o size=1M tmpfs "$tmp/full" 2> /dev/null; then
  mounted=$tmp/full
  start full "${long[@]}"
  finish full
  [ "$rc" = 2 ] || fail "full: exit $rc, expected 2"
  grep -q '^gransph: error: cannot write .*\(No space left on device\|no space left on the device\)' "$tmp/err" ||
    fail "full: the message does not say the disk is full"
  kept_named full
  [ -z "$(find "$tmp/full" -name '.*.tmp*')" ] || fail "full: temporary files left"
  cp -r "$tmp/full" "$tmp/full_copy"
  umount "$tmp/full"
  mounted=""
  rm -rf "$tmp/full"
  mv "$tmp/full_copy" "$tmp/full"
  continues full
else
  echo "not checked: the disk full (a tmpfs cannot be mounted here: not root?)"
fi

# 4. SIGINT to mpirun once frame 5 is there: it sends SIGTERM to the ranks (and SIGKILL a second
#    later); they stop with one message naming what is kept, and mpirun exits non-zero.
start interrupted "${long[@]}"
wait_for "$tmp/interrupted/frames/small_collapse_000005.pvtu"
l=$(launcher)
pids=$(ranks_of "$l")
kill -INT "$l"
finish interrupted
no_rank_left $pids
kept_named interrupted
continues interrupted
