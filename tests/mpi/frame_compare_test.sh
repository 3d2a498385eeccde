#!/usr/bin/env bash
# frame_compare on a 3D DEM run's frames (issue 28: it segfaulted on their field data's strings,
# crs_wkt, crs_name and axes): a frame and its copy, and the same run again, are the same (exit 0);
# the run on the same DEM with a CRS (a .prj beside it) differs in crs_wkt only, a later frame in
# its points, a copy with an array renamed in that array: each exit 1, naming what differs. With
# MPIEXEC: the run with the CRS on 2 ranks (.pvtu pieces, the strings in the pvtu's field data) is
# the serial one.
# Usage: frame_compare_test.sh GRANSPH FRAME_COMPARE [MPIEXEC]
set -euo pipefail
gransph=$1
frame_compare=$2
mpiexec=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# A 15° plane falling east, 40 × 24 cells of 1 cm (ESRI ASCII grid), and a 6 × 8 × 4 cm release.
awk 'BEGIN { n = 40; m = 24; c = 0.01; t = sin(15 * atan2(1, 1) / 45) / cos(15 * atan2(1, 1) / 45);
  printf "ncols %d\nnrows %d\nxllcorner 1000.0\nyllcorner 2000.0\ncellsize %g\nNODATA_value -9999\n", n, m, c;
  for (r = 0; r < m; r++) { for (k = 0; k < n; k++) printf "%.6f ", -t * (k + 0.5) * c; printf "\n" } }' >"$tmp/plane.asc"
cat >"$tmp/dem.toml" <<TOML
[case]
dimension = 3
end_time = 0.02
output_interval = 0.01
slip_surfaces = false
[material]
density = 1500.0
youngs_modulus = 1.0e5
poisson_ratio = 0.3
friction_angle = 30.0
[bed]
surface_file = "plane.asc"
condition = "friction"
friction_angle = 30.0
[release]
polygon = [[1000.05, 2000.08], [1000.11, 2000.08], [1000.11, 2000.16], [1000.05, 2000.16]]
depth = 0.04
[numerics]
particle_spacing = 0.01
TOML
mkdir "$tmp/crs"
cp "$tmp/plane.asc" "$tmp/dem.toml" "$tmp/crs/"
echo 'PROJCS["WGS_1984_UTM_Zone_16N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",-87.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Meter",1.0]]' >"$tmp/crs/plane.prj"
"$gransph" run "$tmp/dem.toml" --out "$tmp/a" --threads 1 --quiet
"$gransph" run "$tmp/dem.toml" --out "$tmp/b" --threads 1 --quiet
"$gransph" run "$tmp/crs/dem.toml" --out "$tmp/c" --threads 1 --quiet
grep -q '"crs_name": "WGS 84 / UTM zone 16N"' "$tmp/c/run.json" || fail "the run with a .prj has no CRS"
frame=$tmp/a/frames/dem_000001.vtu
grep -aq 'Name="crs_wkt"' "$frame" || fail "the DEM frame has no crs_wkt field data"

# same A B: exit 0, nothing said.  differs A B WHAT: exit 1, WHAT on stderr.
same() {
  local rc=0
  "$frame_compare" "$1" "$2" 2>"$tmp/err" || rc=$?
  [ "$rc" = 0 ] || fail "frame_compare $1 $2: exit $rc, expected 0 (the same): $(cat "$tmp/err")"
}
differs() {
  local rc=0
  "$frame_compare" "$1" "$2" 2>"$tmp/err" || rc=$?
  [ "$rc" = 1 ] || fail "frame_compare $1 $2: exit $rc, expected 1 (they differ): $(cat "$tmp/err")"
  grep -q "$3" "$tmp/err" || fail "frame_compare $1 $2 says '$(cat "$tmp/err")', expected '$3'"
}
cp "$frame" "$tmp/copy.vtu"
same "$frame" "$tmp/copy.vtu"
same "$frame" "$tmp/b/frames/dem_000001.vtu"
differs "$frame" "$tmp/c/frames/dem_000001.vtu" "field data crs_wkt: differs"
differs "$frame" "$tmp/a/frames/dem_000002.vtu" "point 0 (by kind and id) differs"
# The same bytes but for an array's name (in the XML header; the appended data untouched).
python3 -c "import sys; d = open(sys.argv[1], 'rb').read(); open(sys.argv[2], 'wb').write(d.replace(b'Name=\"eta\"', b'Name=\"etb\"', 1))" \
  "$frame" "$tmp/renamed.vtu"
differs "$frame" "$tmp/renamed.vtu" "point array eta: not in both"
if [ -n "$mpiexec" ]; then  # the run with a CRS: non-empty strings in the pvtu
  export HWLOC_COMPONENTS=-gl  # as mpi_test.sh
  "$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gransph" run "$tmp/crs/dem.toml" --out "$tmp/ranks2" --threads 1 --quiet
  for f in "$tmp"/c/frames/*.vtu; do
    pvtu=$tmp/ranks2/frames/$(basename "$f" .vtu).pvtu
    [ -f "$pvtu" ] || fail "the 2-rank run wrote no $(basename "$pvtu")"
    same "$f" "$pvtu"
  done
  differs "$frame" "$tmp/ranks2/frames/dem_000001.pvtu" "field data crs_wkt: differs"
fi
echo "ok: frame_compare on 3D DEM frames (same, rerun the same; CRS, points and a renamed array told apart)"
