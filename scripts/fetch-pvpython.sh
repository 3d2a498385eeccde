#!/usr/bin/env bash
# Unpacks Debian 12's ParaView (packages paraview and python3-paraview, 5.11, 73 MB to download,
# 530 MB unpacked) into a scratch folder for the `paraview` test, without installing it: Debian's
# paraview conflicts with libvtk9-dev, which gransph builds against. Never `apt install paraview`.
# Library packages they depend on that are not installed (neither one of the alternatives) are
# unpacked beside them. Writes DIR/pvpython, a wrapper that sets LD_LIBRARY_PATH and PYTHONPATH.
# Idempotent: a folder already unpacked is left as it is.
# Debian's ParaView renders through X only (no OSMesa or EGL): off-screen it needs an X server,
# Xvfb (Debian package xvfb, installed by scripts/setup.sh): scripts/pvpython-offscreen.sh starts one.
# Usage: scripts/fetch-pvpython.sh [DIR]   (default: build/pvpython)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=${1:-"$here/build/pvpython"}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
packages=(paraview python3-paraview)

if [ -x "$dir/pvpython" ] && [ -f "$dir/.unpacked" ]; then
  echo "fetch-pvpython: $dir/pvpython is there ($(cat "$dir/.unpacked"))"
  exit 0
fi

# The library packages among the dependencies that are not installed: a group of alternatives
# (`|Depends:` lines, then the last one) is satisfied when any of them is installed. The python3-*
# ones (matplotlib, twisted, autobahn) are left out: the script and the test do not use them.
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing_libraries() {
  apt-cache depends "${packages[@]}" | awk '/^ *\|?Depends: [^<]/ { print ($1 == "|Depends:" ? "|" : "") $2 }' |
    while read -r dep; do
      group+=("${dep#|}")
      [ "${dep:0:1}" = "|" ] && continue
      ok=0
      for p in "${group[@]}"; do installed "$p" && ok=1; done
      [ $ok = 0 ] && [ "${group[0]#lib}" != "${group[0]}" ] && echo "${group[0]}"
      group=()
    done | sort -u
}

debs="$dir/debs"
rm -rf "$debs" "$dir/root.tmp"
mkdir -p "$debs" "$dir/root.tmp"
mapfile -t extra < <(missing_libraries)
echo "fetch-pvpython: downloading ${packages[*]} ${extra[*]} into $debs"
download() { (cd "$debs" && apt-get download -q "${packages[@]}" "${extra[@]}" > "$dir/download.log" 2>&1); }
if ! download; then
  if [ "$(id -u)" -ne 0 ]; then cat "$dir/download.log" >&2; echo "fetch-pvpython: apt-get download failed" >&2; exit 1; fi
  apt-get update -q > /dev/null  # no package lists yet (a fresh machine)
  download || { cat "$dir/download.log" >&2; echo "fetch-pvpython: apt-get download failed" >&2; exit 1; }
fi
for deb in "$debs"/*.deb; do dpkg-deb -x "$deb" "$dir/root.tmp"; done
version=$(dpkg-deb -f "$debs"/paraview_*.deb Version)
rm -rf "$dir/root" "$debs" "$dir/.unpacked"
mv "$dir/root.tmp" "$dir/root"

multiarch=$(basename "$(ls -d "$dir"/root/usr/lib/*-linux-gnu | head -1)")
lib="$dir/root/usr/lib/$multiarch"
cat > "$dir/pvpython.tmp" << EOF
#!/bin/sh
# pvpython from Debian's paraview $version, unpacked (not installed) by scripts/fetch-pvpython.sh.
export LD_LIBRARY_PATH="$lib:$lib/paraview-5.11\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
export PYTHONPATH="$dir/root/usr/lib/python3/dist-packages\${PYTHONPATH:+:\$PYTHONPATH}"
exec "$dir/root/usr/bin/pvpython" "\$@"
EOF
chmod +x "$dir/pvpython.tmp"
mv "$dir/pvpython.tmp" "$dir/pvpython"

# pvpython must start and import paraview.simple (no display needed for that).
echo 'from paraview.simple import *' > "$dir/import_check.py"
if ! (unset DISPLAY; "$dir/pvpython" --force-offscreen-rendering "$dir/import_check.py") > "$dir/import_check.log" 2>&1; then
  echo "fetch-pvpython: $dir/pvpython does not start (output in $dir/import_check.log); libraries not found:" >&2
  LD_LIBRARY_PATH="$lib:$lib/paraview-5.11" ldd "$dir/root/usr/bin/pvpython" | grep "not found" >&2 || true
  exit 1
fi
echo "paraview $version" > "$dir/.unpacked"
echo "fetch-pvpython: $dir/pvpython (paraview $version)"
