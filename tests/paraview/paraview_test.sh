#!/usr/bin/env bash
# The ParaView script beside a run (OUTDIR/<case>_paraview.py) in pvpython: a small 2D collapse (with
# its slip surfaces) and a tiny 3D one. Each script, run from another folder, must exit 0 and save a
# screenshot that is a picture (coloured discs; in 2D the red slip iso-line too).
# pvpython: $GRANSPH_PVPYTHON, else PVDIR/pvpython (unpacked by scripts/fetch-pvpython.sh, which
# scripts/test.sh runs), else pvpython on PATH; none: skipped (exit 77). Debian's ParaView renders
# through X only: without a DISPLAY the test starts its own Xvfb (none: skipped).
# Usage: paraview_test.sh GRANSPH SOURCE_DIR PVDIR
set -u
gransph=$1 src=$2 pvdir=$3
skip() { echo "SKIPPED: $*"; exit 77; }
pvpython=${GRANSPH_PVPYTHON:-}
[ -z "$pvpython" ] && [ -x "$pvdir/pvpython" ] && pvpython=$pvdir/pvpython
[ -z "$pvpython" ] && pvpython=$(command -v pvpython)
[ -n "$pvpython" ] || skip "no pvpython (scripts/fetch-pvpython.sh unpacks Debian's into $pvdir; or set GRANSPH_PVPYTHON)"

work=$(mktemp -d)
xvfb=
trap '[ -n "$xvfb" ] && kill "$xvfb"; rm -rf "$work"' EXIT
if [ -z "${DISPLAY:-}" ]; then
  command -v Xvfb > /dev/null || skip "no DISPLAY and no Xvfb (Debian package xvfb; scripts/setup.sh installs it)"
  mkfifo "$work/display"
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3> "$work/display" 2> "$work/xvfb.log" &
  xvfb=$!
  read -r -t 30 number < "$work/display" || { cat "$work/xvfb.log"; echo "FAILED: Xvfb did not start"; exit 1; }
  export DISPLAY=:$number
fi

fails=0
fail() { fails=$((fails + 1)); echo "FAILED: $*"; }
# run_and_view NAME arg|env -- gransph run arguments...: the screenshot asked for by --screenshot or
# by GRANSPH_PARAVIEW_SCREENSHOT; the red slip line looked for when the run wrote slip surfaces.
run_and_view() {
  local name=$1 how=$2 script png=$work/$1.png; shift 3
  "$gransph" run "$@" --out "$work/$name" --threads 2 --quiet > "$work/$name.log" 2>&1 || { fail "$name: the run"; cat "$work/$name.log"; return; }
  script=$(ls "$work/$name"/*_paraview.py) || { fail "$name: no script"; return; }
  mkdir -p "$work/elsewhere"
  if [ "$how" = arg ]; then
    (cd "$work/elsewhere" && "$pvpython" --force-offscreen-rendering "$script" --screenshot "$png")
  else
    (cd "$work/elsewhere" && GRANSPH_PARAVIEW_SCREENSHOT=$png "$pvpython" --force-offscreen-rendering "$script")
  fi > "$work/$name.pv.log" 2>&1 || { fail "$name: pvpython exit $?"; grep -v '^ *[0-9]* *0x' "$work/$name.pv.log" | tail -20; }
  [ -s "$png" ] || { fail "$name: no screenshot"; return; }
  local red=0
  ls "$work/$name"/*_slip.pvd > /dev/null 2>&1 && red=50
  python3 "$src/tests/paraview/png_check.py" "$png" --min-red $red || fail "$name: the screenshot"
  if [ -n "${GRANSPH_PARAVIEW_KEEP:-}" ]; then cp "$png" "$GRANSPH_PARAVIEW_KEEP/"; fi
}

run_and_view collapse_2d arg -- "$src/tests/robustness/small_collapse.toml"
run_and_view collapse_3d env -- "$src/cases/channel_collapse_3d.toml" --set case.end_time=0.02 \
  --set numerics.particle_spacing=0.01 --set column.width=0.08 --set column.height=0.06 --set column.depth=0.04 \
  --set bed.length=0.3

[ $fails -eq 0 ] && echo "paraview: both scripts ran and rendered" && exit 0
exit 1
