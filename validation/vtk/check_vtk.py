#!/usr/bin/env python3
"""Reads every VTK file of a `caking run` folder back with VTK's own XML reader and checks it.

    python3 validation/vtk/check_vtk.py RUN_DIR SCENE.toml

The scene must give its spheres by `[particles.packing]` (one radius) and a `[simulation] dt`.
Checked, independently of caking's writer:
  - `particles.pvd` and `bridges.pvd` are VTK Collection files whose every DataSet exists, the
    same snapshots in both, times non-decreasing; a `snapshot_N.vtu` has time N * dt (to 1e-12
    relative: the engine adds dt once a step, so the time carries about N rounding errors of
    1e-16);
  - every particle file, read by vtkXMLUnstructuredGridReader, has the scene's particle count,
    every radius equal to the scene's, the point fields with their component counts, one vertex
    cell per particle, finite values;
  - every bridge file has one line cell per bridge from the centre of particle i, force > 0,
    volume > 0, gap finite and at least minus the sum of the radii, and each particle's `bridges`
    field equals the number of bridge cells that name it;
  - the end state agrees with the last row of series.csv (bridges, and contacts = half the sum
    of `coordination`), and the pulled state holds kinematic particles (`group` >= 0).
Exits 1 with the failures listed, 0 when every check holds.
"""

import csv
import math
import os
import sys
import tomllib
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

PARTICLE_FIELDS = {
    "radius": 1,
    "id": 1,
    "velocity": 3,
    "angular_velocity": 3,
    "force": 3,
    "torque": 3,
    "coordination": 1,
    "bridges": 1,
    "group": 1,
}
BRIDGE_FIELDS = {"force": 1, "volume": 1, "gap": 1, "i": 1, "j": 1}
VTK_VERTEX, VTK_LINE = 1, 3

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
    return ok


def read_grid(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    return grid


def arrays(path, data, expected):
    out = {}
    names = {data.GetArrayName(k) for k in range(data.GetNumberOfArrays())}
    check(names == set(expected), f"{path}: fields {sorted(names)}, expected {sorted(expected)}")
    for name, components in expected.items():
        a = data.GetArray(name)
        if not check(a is not None, f"{path}: no field {name}"):
            continue
        check(
            a.GetNumberOfComponents() == components,
            f"{path}: {name} has {a.GetNumberOfComponents()} components",
        )
        values = vtk_to_numpy(a)
        check(bool((values == values).all()) and bool(abs(values.astype(float)).max(initial=0) < math.inf),
              f"{path}: {name} holds a value that is not finite")
        out[name] = values
    return out


def collection(path):
    root = ET.parse(path).getroot()
    check(root.tag == "VTKFile" and root.get("type") == "Collection", f"{path}: not a VTK Collection")
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def main(run_dir, scene_path):
    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    count = scene["particles"]["packing"]["count"]
    radius = scene["particles"]["packing"]["radius"]
    dt = scene["simulation"]["dt"]
    particles = collection(os.path.join(run_dir, "particles.pvd"))
    bridges = collection(os.path.join(run_dir, "bridges.pvd"))
    check(len(particles) > 0, "particles.pvd lists no snapshot")
    check(
        [t for t, _ in bridges] == [t for t, _ in particles]
        and [f.replace("_bridges.vtu", ".vtu") for _, f in bridges] == [f for _, f in particles],
        "bridges.pvd does not list the snapshots of particles.pvd",
    )
    times = [t for t, _ in particles]
    check(times == sorted(times), f"times not in order: {times}")
    listed = {f for _, f in particles} | {f for _, f in bridges}
    on_disk = {f for f in os.listdir(run_dir) if f.endswith(".vtu")}
    check(listed == on_disk, f"files listed {sorted(listed)} but on disk {sorted(on_disk)}")
    states = {}
    for (time, name), (_, bname) in zip(particles, bridges):
        if name.startswith("snapshot_"):
            step = int(name[len("snapshot_"):-len(".vtu")])
            check(abs(time - step * dt) <= 1e-12 * max(step * dt, dt), f"{name}: time {time} != {step} * {dt}")
        grid = read_grid(os.path.join(run_dir, name))
        if not check(grid.GetPoints() is not None, f"{name}: VTK read no points"):
            continue
        check(grid.GetNumberOfPoints() == count, f"{name}: {grid.GetNumberOfPoints()} points, scene has {count}")
        check(grid.GetNumberOfCells() == count, f"{name}: {grid.GetNumberOfCells()} cells")
        check(all(grid.GetCellType(k) == VTK_VERTEX for k in range(grid.GetNumberOfCells())), f"{name}: not vertices")
        p = arrays(name, grid.GetPointData(), PARTICLE_FIELDS)
        if "radius" in p:
            check(bool((p["radius"] == radius).all()), f"{name}: radii differ from the scene's {radius}")
        if "id" in p:
            check(list(p["id"]) == list(range(count)), f"{name}: ids not 0..{count}")
        points = vtk_to_numpy(grid.GetPoints().GetData())
        bgrid = read_grid(os.path.join(run_dir, bname))
        nb = bgrid.GetNumberOfCells()
        if not check(nb == 0 or bgrid.GetPoints() is not None, f"{bname}: VTK read no points"):
            continue
        check(bgrid.GetNumberOfPoints() == 2 * nb, f"{bname}: {bgrid.GetNumberOfPoints()} points for {nb} lines")
        check(all(bgrid.GetCellType(k) == VTK_LINE for k in range(nb)), f"{bname}: not lines")
        b = arrays(bname, bgrid.GetCellData(), BRIDGE_FIELDS) if nb > 0 else {}
        if nb > 0 and len(b) == len(BRIDGE_FIELDS):
            bpoints = vtk_to_numpy(bgrid.GetPoints().GetData())
            check(bool((bpoints[0::2] == points[b["i"]]).all()), f"{bname}: a line does not start at particle i")
            check(bool((b["i"] < b["j"]).all()) and int(b["j"].max()) < count, f"{bname}: bad particle ids")
            check(bool((b["force"] > 0).all()), f"{bname}: a bridge force is not positive")
            check(bool((b["volume"] > 0).all()), f"{bname}: a bridge volume is not positive")
            check(bool((b["gap"] > -2 * radius).all()), f"{bname}: a gap below -2 R")
            per_particle = [0] * count
            for i, j in zip(b["i"], b["j"]):
                per_particle[i] += 1
                per_particle[j] += 1
            check(list(p.get("bridges", [])) == per_particle, f"{name}: `bridges` differs from the bridge file")
        states[name] = (p, nb)
    with open(os.path.join(run_dir, "series.csv")) as f:
        last = list(csv.DictReader(f))[-1]
    if check("end.vtu" in states, "no end.vtu"):
        p, nb = states["end.vtu"]
        check(int(last["bridges"]) == nb, f"end: {nb} bridges, series.csv's last row {last['bridges']}")
        check(
            2 * int(last["contacts"]) == int(p["coordination"].sum()),
            f"end: coordination sums to {p['coordination'].sum()}, series.csv has {last['contacts']} contacts",
        )
        check(int((p["group"] >= 0).sum()) > 0, "end: no kinematic particle")
    if failures:
        print("\n".join(f"FAIL {m}" for m in failures))
        return 1
    print(f"vtk: {len(particles)} snapshots of {count} particles read back with VTK {vtk.vtkVersion.GetVTKVersion()}: ok")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
