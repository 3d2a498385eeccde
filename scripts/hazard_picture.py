#!/usr/bin/python3
"""A picture of a run's deposit on its DEM: the DEM's hillshade (gdaldem), the deposit depth
(maps/deposit_depth.tif) over it in colour, the release polygon (run.json) outlined in blue, a
100 m scale bar (bottom left), a north arrow (top right: the maps are north-up) and a colour bar
from 0 to the largest value (top left). Written as PNG through GDAL.

Usage: scripts/hazard_picture.py RUN_DIR DEM.tif OUT.png [--field deposit_depth|max_flow_height|max_speed]
"""
import json
import os
import sys

import numpy as np
from osgeo import gdal


def colour(v, vmax):
    # A perceptual ramp from pale yellow through orange to dark red.
    stops = np.array([[255, 255, 178], [254, 204, 92], [253, 141, 60], [240, 59, 32], [189, 0, 38]], float)
    t = np.clip(v / vmax, 0, 1) * (len(stops) - 1)
    i = np.minimum(t.astype(int), len(stops) - 2)
    f = (t - i)[..., None]
    return stops[i] * (1 - f) + stops[i + 1] * f


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    field = "deposit_depth"
    for a in sys.argv[1:]:
        if a.startswith("--field="):
            field = a.split("=", 1)[1]
    run, dem_file, out = args
    values = gdal.Open(os.path.join(run, "maps", field + ".tif"))
    g = values.GetGeoTransform()
    v = values.ReadAsArray().astype(float)
    v[v == -9999] = np.nan
    # The DEM's hillshade on the maps' grid.
    dem = gdal.Warp("", dem_file, format="MEM", outputBounds=[g[0], g[3] + g[5] * values.RasterYSize,
                                                              g[0] + g[1] * values.RasterXSize, g[3]],
                    xRes=g[1], yRes=-g[5], resampleAlg="bilinear")
    shade = gdal.DEMProcessing("", dem, "hillshade", format="MEM", azimuth=315, altitude=45).ReadAsArray().astype(float)
    scale = 6  # pixels per cell
    lo, hi = np.percentile(shade, [2, 98])
    shade = 60 + 180 * np.clip((shade - lo) / max(hi - lo, 1e-9), 0, 1)
    rgb = np.repeat(shade[..., None], 3, axis=2)
    vmax = np.nanmax(v) if np.isfinite(np.nanmax(v)) else 1.0
    wet = np.nan_to_num(v) > 0.01 * vmax
    rgb[wet] = 0.35 * rgb[wet] + 0.65 * colour(v[wet], vmax)
    img = np.kron(rgb, np.ones((scale, scale, 1)))
    h, w = img.shape[:2]
    # The release polygon, from the run's resolved case.
    polygon = json.load(open(os.path.join(run, "run.json")))["case"]["release"]["polygon"]
    for (xa, ya), (xb, yb) in zip(polygon, polygon[1:] + polygon[:1]):
        for t in np.linspace(0, 1, 400):
            cx = ((xa + t * (xb - xa)) - g[0]) / g[1] * scale
            cy = ((ya + t * (yb - ya)) - g[3]) / g[5] * scale
            if 0 <= cx < w - 1 and 0 <= cy < h - 1:
                img[int(cy):int(cy) + 2, int(cx):int(cx) + 2] = [30, 90, 220]
    # Scale bar (100 m) and north arrow, bottom left and top right.
    px = int(round(100.0 / g[1] * scale))
    img[h - 30:h - 24, 20:20 + px] = 0
    for k in range(0, 40):
        half = k // 3
        img[20 + k, w - 40 - half:w - 40 + half + 1] = 0
    # Colour bar, top left: 0 .. vmax.
    for k in range(200):
        img[20:34, 20 + k] = colour(np.array(k / 199.0 * vmax), vmax)
    drv = gdal.GetDriverByName("MEM").Create("", w, h, 3, gdal.GDT_Byte)
    for b in range(3):
        drv.GetRasterBand(b + 1).WriteArray(np.clip(img[..., b], 0, 255).astype(np.uint8))
    tmp = out + ".tmp.png"
    gdal.GetDriverByName("PNG").CreateCopy(tmp, drv)
    os.replace(tmp, out)
    if os.path.exists(tmp + ".aux.xml"):
        os.remove(tmp + ".aux.xml")
    print(f"{out}: {field} 0 - {vmax:.3g} (colour bar, top left), scale bar 100 m, north up (arrow, top right)")


if __name__ == "__main__":
    main()
