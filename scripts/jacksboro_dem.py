#!/usr/bin/python3
"""Crops the USGS elevation grid of the Jacksboro fault region that Debian's python-matplotlib-data
ships (sample_data/jacksboro_fault_dem.npz: 344 x 403 cells at 3 arc-seconds, elevations in metres,
with its bounds) and warps the crop to UTM zone 16N (EPSG:32616) at 10 m cells (cubic spline) as
GeoTIFF, for cases/terrain/jacksboro_landslide.toml. The raw data stays out of the repository.

Usage: scripts/jacksboro_dem.py [OUT.tif]   (default: cases/terrain/jacksboro_dem.tif)
"""
import os
import sys

import numpy as np
from osgeo import gdal, osr

SOURCE = "/usr/share/matplotlib/mpl-data/sample_data/jacksboro_fault_dem.npz"
# The crop, in the grid's cells (row 0 the north edge): the east face of the ridge at about
# 84.23 W, 36.48 N, falling some 500 m to the east at 20-30 degrees.
ROWS, COLUMNS = (296, 320), (212, 240)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "cases", "terrain", "jacksboro_dem.tif")
    if not os.path.exists(SOURCE):
        sys.exit(f"jacksboro_dem.py: {SOURCE} not found; install Debian's python-matplotlib-data")
    dem = np.load(SOURCE)
    z = dem["elevation"].astype(np.float32)
    # The file's 'ymin' is its north edge (the first row), 'ymax' its south edge.
    west, north = float(dem["xmin"]), max(float(dem["ymin"]), float(dem["ymax"]))
    dx, dy = float(dem["dx"]), float(dem["dy"])
    r0, r1 = ROWS
    c0, c1 = COLUMNS
    crop = z[r0:r1, c0:c1]
    geographic = gdal.GetDriverByName("MEM").Create("", crop.shape[1], crop.shape[0], 1, gdal.GDT_Float32)
    geographic.SetGeoTransform([west + c0 * dx, dx, 0.0, north - r0 * dy, 0.0, -dy])
    wgs84 = osr.SpatialReference()
    wgs84.ImportFromEPSG(4326)
    geographic.SetProjection(wgs84.ExportToWkt())
    geographic.GetRasterBand(1).WriteArray(crop)
    tmp = out + ".tmp.tif"
    gdal.Warp(tmp, geographic, dstSRS="EPSG:32616", xRes=10.0, yRes=10.0, resampleAlg="cubicspline",
              dstNodata=-9999.0, creationOptions=["COMPRESS=DEFLATE"])
    os.replace(tmp, out)  # whole or absent
    info = gdal.Info(out, format="json")
    corners = info["cornerCoordinates"]
    print(f"{out}: {info['size'][0]} x {info['size'][1]} cells of 10 m, UTM 16N, "
          f"[{corners['upperLeft'][0]:.0f}, {corners['lowerRight'][1]:.0f}] - "
          f"[{corners['lowerRight'][0]:.0f}, {corners['upperLeft'][1]:.0f}]")


if __name__ == "__main__":
    main()
