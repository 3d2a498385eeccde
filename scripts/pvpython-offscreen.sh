#!/usr/bin/env bash
# Runs pvpython off-screen, also on a machine with no display: Debian's ParaView renders through X
# only (no OSMesa, no EGL), so without DISPLAY this starts a private Xvfb (Debian package xvfb; the
# display number chosen by Xvfb itself, -displayfd, so parallel runs do not collide), runs
# `pvpython --force-offscreen-rendering ARGS...` on it and stops it.
# pvpython: $GRANSPH_PVPYTHON, else build/pvpython/pvpython (scripts/fetch-pvpython.sh), else
# pvpython on PATH.
# Usage: scripts/pvpython-offscreen.sh OUTDIR/<case>_paraview.py --screenshot a.png
# Exit: pvpython's; 77 when there is no pvpython or no X server to be had.
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
pvpython=${GRANSPH_PVPYTHON:-}
[ -z "$pvpython" ] && [ -x "$here/build/pvpython/pvpython" ] && pvpython=$here/build/pvpython/pvpython
[ -z "$pvpython" ] && pvpython=$(command -v pvpython)
if [ -z "$pvpython" ]; then
  echo "pvpython-offscreen: no pvpython (scripts/fetch-pvpython.sh unpacks Debian's into build/pvpython; or set GRANSPH_PVPYTHON)" >&2
  exit 77
fi
if [ -n "${DISPLAY:-}" ]; then exec "$pvpython" --force-offscreen-rendering "$@"; fi
if ! command -v Xvfb > /dev/null; then
  echo "pvpython-offscreen: no DISPLAY and no Xvfb (Debian package xvfb; scripts/setup.sh installs it)" >&2
  exit 77
fi
tmp=$(mktemp -d)
xvfb=
trap '[ -n "$xvfb" ] && kill "$xvfb" 2> /dev/null; rm -rf "$tmp"' EXIT
mkfifo "$tmp/display"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3> "$tmp/display" 2> "$tmp/xvfb.log" &
xvfb=$!
if ! read -r -t 30 number < "$tmp/display"; then
  echo "pvpython-offscreen: Xvfb did not start:" >&2
  cat "$tmp/xvfb.log" >&2
  exit 1
fi
DISPLAY=:$number "$pvpython" --force-offscreen-rendering "$@"
