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
# Wait for Xvfb to be gone: one still shutting down removes its socket /tmp/.X11-unix/X<n> after
# its lock, and so the socket of a next Xvfb that took the same number.
trap '[ -n "$xvfb" ] && { kill "$xvfb"; wait "$xvfb"; } 2> /dev/null; rm -rf "$tmp"' EXIT
mkfifo "$tmp/display"
# -noreset: by default an X server resets when its last client disconnects and drops connections
# that arrive meanwhile. Without it pvpython's render window failed to connect ("bad X server
# connection") in 1 run of 8 to 1 of 2 here, and a plain Xlib client that connects and disconnects
# in a loop lost 5-25 % of its connections; with it, none of 400 and 12 pvpython runs of 12.
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3> "$tmp/display" 2> "$tmp/xvfb.log" &
xvfb=$!
if ! read -r -t 30 number < "$tmp/display"; then
  echo "pvpython-offscreen: Xvfb did not start:" >&2
  cat "$tmp/xvfb.log" >&2
  exit 1
fi
DISPLAY=:$number "$pvpython" --force-offscreen-rendering "$@"
