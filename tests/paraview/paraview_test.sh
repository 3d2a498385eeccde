#!/usr/bin/env bash
# The ParaView script beside a run (OUTDIR/<case>_paraview.py) in pvpython: a small 2D collapse (with
# its slip surfaces), the same on 2 MPI ranks (.pvtu frames) and a tiny 3D one. Each script, run from another folder, must exit 0 and save a
# screenshot that is a picture (coloured discs; the red slip iso-line, in 3D iso-surface, too).
# pvpython: $GRANSPH_PVPYTHON, else PVDIR/pvpython (unpacked by scripts/fetch-pvpython.sh, which
# scripts/test.sh runs), else pvpython on PATH; run by scripts/pvpython-offscreen.sh, which starts
# an Xvfb when there is no DISPLAY (Debian's ParaView renders through X only). No pvpython or no X
# server: skipped (exit 77).
# Usage: paraview_test.sh GRANSPH SOURCE_DIR PVDIR
set -u
gransph=$1 src=$2 pvdir=$3
if [ -z "${GRANSPH_PVPYTHON:-}" ] && [ -x "$pvdir/pvpython" ]; then export GRANSPH_PVPYTHON=$pvdir/pvpython; fi
if [ -z "${GRANSPH_PVPYTHON:-}" ] && ! command -v pvpython > /dev/null; then
  echo "SKIPPED: no pvpython (scripts/fetch-pvpython.sh unpacks Debian's into $pvdir; or set GRANSPH_PVPYTHON)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fails=0
fail() { fails=$((fails + 1)); echo "FAILED: $*"; }
# run_and_view NAME arg|env -- gransph run arguments...: the screenshot asked for by --screenshot or
# by GRANSPH_PARAVIEW_SCREENSHOT; the red slip line looked for when the run wrote slip surfaces.
# A NAME ending in _mpi runs on 2 MPI ranks (frames as .pvtu pieces), when mpirun is there.
run_and_view() {
  local name=$1 how=$2 script png=$work/$1.png launch=(); shift 3
  if [[ $name == *_mpi ]]; then
    command -v mpirun > /dev/null || { echo "$name: no mpirun, not run"; return; }
    launch=(mpirun -n 2 --oversubscribe --bind-to none)
    [ "$(id -u)" = 0 ] && launch+=(--allow-run-as-root)
  fi
  HWLOC_COMPONENTS=-gl "${launch[@]}" "$gransph" run "$@" --out "$work/$name" --threads "$([ ${#launch[@]} -gt 0 ] && echo 1 || echo 2)" --quiet > "$work/$name.log" 2>&1 || { fail "$name: the run"; cat "$work/$name.log"; return; }
  if [[ $name == *_mpi ]] && ! ls "$work/$name"/frames/*.pvtu > /dev/null 2>&1; then fail "$name: no .pvtu frames"; return; fi
  script=$(ls "$work/$name"/*_paraview.py) || { fail "$name: no script"; return; }
  mkdir -p "$work/elsewhere"
  if [ "$how" = arg ]; then
    (cd "$work/elsewhere" && "$src/scripts/pvpython-offscreen.sh" "$script" --screenshot "$png")
  else
    (cd "$work/elsewhere" && GRANSPH_PARAVIEW_SCREENSHOT=$png "$src/scripts/pvpython-offscreen.sh" "$script")
  fi > "$work/$name.pv.log" 2>&1
  local rc=$?
  if [ $rc -eq 77 ]; then echo "SKIPPED: $(cat "$work/$name.pv.log")"; exit 77; fi
  [ $rc -eq 0 ] || { fail "$name: pvpython exit $rc"; grep -v '^ *[0-9]* *0x' "$work/$name.pv.log" | tail -20; }
  [ -s "$png" ] || { fail "$name: no screenshot"; return; }
  local red=0
  ls "$work/$name"/*_slip.pvd > /dev/null 2>&1 && red=50
  python3 "$src/tests/paraview/png_check.py" "$png" --min-red $red || fail "$name: the screenshot"
  if [ -n "${GRANSPH_PARAVIEW_KEEP:-}" ]; then cp "$png" "$GRANSPH_PARAVIEW_KEEP/"; fi
}

run_and_view collapse_2d arg -- "$src/tests/robustness/small_collapse.toml"
run_and_view collapse_2d_mpi arg -- "$src/tests/robustness/small_collapse.toml"
# 3D: long enough (0.1 s, ≈ 6 s) for the band to form: its red iso-surface shows through the
# see-through material.
run_and_view collapse_3d env -- "$src/cases/channel_collapse_3d.toml" --set case.end_time=0.1 \
  --set numerics.particle_spacing=0.01 --set column.depth=0.08

[ $fails -eq 0 ] && echo "paraview: the scripts ran and rendered" && exit 0
exit 1
