#!/usr/bin/python3
"""A synthetic 3D run in the solver's output format, to look at the renderer's 3D views.

    /usr/bin/python3 scripts/synthetic_3d_run.py OUTDIR [--frames N]
    gransph-render OUTDIR                 # oblique view -> OUTDIR/png/<field>/
    gransph-render OUTDIR --clip z=0.05   # cut          -> OUTDIR/png/<field>_clip_z0.05/

A column of 40 x 30 x 12 material particles (dx = 5 mm) in a channel 60 mm wide, on a bed
inclined at 10 degrees with side walls (z < 0 and z > 0.06), slumping downslope over N frames
(default 3): it spreads and thins, and plastic strain grows in a band along a failure plane
from the upslope top edge to the foot, highest near the wall-free centre. World frame: x
horizontal downslope, y up, z across the channel. Needs Debian's python3-vtk9 and numpy.
"""
import argparse
import math
import os

import numpy as np
import vtk
from vtk.util import numpy_support as ns

DX = 0.005
THETA = math.radians(10)
WIDTH = 0.06  # channel width (z)


def bed_frame(s, n, z):
    """World positions of slope coordinates (s along the bed downslope, n normal to it)."""
    c, si = math.cos(THETA), math.sin(THETA)
    return np.stack([s * c + n * si, -s * si + n * c, z], axis=-1)


def frame(t):
    """Particles at slump fraction t in [0, 1]: positions, kind, plastic strain, velocity."""
    # Boundary: a bed (3 layers) along the whole channel and side walls (2 layers each side).
    s = (np.arange(-4, 160) + 0.5) * DX
    nz = int(round(WIDTH / DX))
    bed = [bed_frame(si, -(k + 0.5) * DX, (kz + 0.5) * DX) for si in s for k in range(3) for kz in range(nz)]
    walls = [bed_frame(si, (j + 0.5) * DX, z) for si in s for j in range(0, 10)
             for z in (-0.5 * DX, -1.5 * DX, WIDTH + 0.5 * DX, WIDTH + 1.5 * DX)]
    boundary = np.array(bed + walls)

    ni, nj, nk = 40, 30, 12
    i, j, k = np.meshgrid(np.arange(ni), np.arange(nj), np.arange(nk), indexing="ij")
    s0, n0, z = (i + 0.5) * DX, (j + 0.5) * DX, (k + 0.5) * DX
    h = n0 / (nj * DX)  # 0 at the bed, 1 at the top
    across = 1 - (2 * z / WIDTH - 1) ** 2  # 1 at the centre, 0 at the walls
    s1 = s0 * (1 + 1.5 * t * h) + 0.05 * t * h * across  # spreads, faster in the middle
    n1 = n0 * (1 - 0.5 * t * h)  # thins
    material = bed_frame(s1, n1, z).reshape(-1, 3)
    # Failure plane from the top upslope edge to the foot: s/L + n/H = 1 in the initial block.
    d = np.abs(s0 / (ni * DX) + n0 / (nj * DX) - 1) / math.hypot(1 / (ni * DX), 1 / (nj * DX))
    strain = (t * 2.0 * np.exp(-(d / (2 * DX)) ** 2) * (0.5 + 0.5 * across)).reshape(-1)
    speed = (0.3 * math.sin(math.pi * t) * h * (0.6 + 0.4 * across) + 1e-4).reshape(-1)
    x = np.vstack([material, boundary])
    kind = np.concatenate([np.zeros(len(material), np.int32), np.ones(len(boundary), np.int32)])
    strain = np.concatenate([strain, np.zeros(len(boundary))])
    speed = np.concatenate([speed, np.zeros(len(boundary))])
    return x, kind, strain, speed


def write_vtu(path, x, kind, strain, speed, time):
    n = len(x)
    grid = vtk.vtkUnstructuredGrid()
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(x, dtype=np.float64), deep=1))
    grid.SetPoints(pts)
    cells = vtk.vtkCellArray()
    for p in range(n):
        cells.InsertNextCell(1)
        cells.InsertCellPoint(p)
    grid.SetCells(vtk.VTK_VERTEX, cells)

    def add(name, values, components=1):
        a = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        a.SetName(name)
        a.SetNumberOfComponents(components)
        grid.GetPointData().AddArray(a)

    velocity = np.zeros((n, 3))
    velocity[:, 0] = speed
    add("velocity", velocity, 3)
    add("displacement", np.zeros((n, 3)), 3)
    add("stress", np.zeros((n, 6)), 6)  # xx yy zz xy yz xz
    add("pressure", np.zeros(n))
    add("plastic_strain", strain)
    add("speed", speed)
    add("density", np.full(n, 1500.0))
    add("eta", np.zeros(n))
    add("kind", kind.astype(np.int32))
    add("id", np.arange(n, dtype=np.int32))
    for name, value in (("TimeValue", time), ("particle_spacing", DX), ("inclination", 10.0),
                        ("dimension", 3.0)):
        a = vtk.vtkDoubleArray()
        a.SetName(name)
        a.InsertNextValue(value)
        grid.GetFieldData().AddArray(a)
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise SystemExit(f"{path}: cannot write the VTU")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("outdir")
    ap.add_argument("--frames", type=int, default=3)
    a = ap.parse_args()
    os.makedirs(os.path.join(a.outdir, "frames"), exist_ok=True)
    name = "synthetic_3d"
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1">', "  <Collection>"]
    for f in range(a.frames):
        t = f / max(a.frames - 1, 1)
        vtu = f"frames/{name}_{f:06d}.vtu"
        write_vtu(os.path.join(a.outdir, vtu), *frame(t), time=0.5 * t)
        lines.append(f'    <DataSet timestep="{0.5 * t:g}" group="" part="0" file="{vtu}"/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    with open(os.path.join(a.outdir, f"{name}.pvd"), "w") as out:
        out.write("\n".join(lines))
    print(f"wrote {a.frames} frames to {a.outdir}")


if __name__ == "__main__":
    main()
