#!/usr/bin/python3
"""Check the sample run file written by RunFile.WritesSampleForPythonCheck.

Usage: /usr/bin/python3 check_run_file.py PATH.h5

Opens PATH.h5 with h5py, checks the layout and the known values (the formulas are documented
beside the test in test_run_file.cpp), then parses the XDMF file beside it and checks that every
referenced dataset exists in the .h5 with the declared dimensions and number type. Exits non-zero
with a message on the first class of mismatch; prints one OK line otherwise.
"""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

DIM = 2
SNAPSHOTS = 3
PARTICLES = 4
PROBE_NAMES = ["left", "right"]
PROBE_TIMES = 5
METADATA_STRINGS = {
    "version": "0.1.0-test",
    "git_commit": "0123456789ab",
    "status": "ok",
    "message": "",
    "scene_path": "scenes/sample.toml",
}
SCENE_TEXT = '[scene]\nname = "sample"\ndim = 2\n'
TIMINGS = {"neighbors": 0.5, "ppe_assembly": 0.125, "ppe_solve": 0.25}


class Mismatch(Exception):
    pass


def expect(condition, message):
    if not condition:
        raise Mismatch(message)


def as_str(value):
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.shape == ():
        return as_str(value[()])
    return str(value)


def expect_array(f, path, expected, dtype_kind="f"):
    expect(path in f, f"missing dataset {path}")
    ds = f[path]
    expect(isinstance(ds, h5py.Dataset), f"{path} is not a dataset")
    expected = np.asarray(expected)
    expect(ds.shape == expected.shape, f"{path}: shape {ds.shape}, expected {expected.shape}")
    expect(ds.dtype.kind == dtype_kind, f"{path}: dtype {ds.dtype}, expected kind {dtype_kind!r}")
    got = ds[()]
    if dtype_kind == "f":
        ok = np.allclose(got, expected, rtol=0.0, atol=1e-12)
    else:
        ok = np.array_equal(got, expected)
    expect(ok, f"{path}: values\n{got}\nexpected\n{expected}")


def expected_particles(s):
    i = np.arange(PARTICLES, dtype=float)
    position = np.stack([0.1 * i + s, 0.2 * i], axis=1)
    velocity = np.stack([s + 0.01 * i, -0.5 * i], axis=1)
    pressure = 1000.0 * s + i
    density = 1000.0 + i + 0.5 * s
    ptype = (np.arange(PARTICLES) % 3).astype(np.int8)
    return position, velocity, pressure, density, ptype


def check_snapshots(f):
    expect("snapshots" in f, "missing group /snapshots")
    snaps = f["snapshots"]
    expect("count" in snaps.attrs, "/snapshots has no 'count' attribute")
    expect(int(snaps.attrs["count"]) == SNAPSHOTS,
           f"/snapshots@count = {snaps.attrs['count']}, expected {SNAPSHOTS}")
    groups = sorted(k for k in snaps.keys() if isinstance(snaps[k], h5py.Group))
    expect(groups == [f"{s:06d}" for s in range(SNAPSHOTS)],
           f"snapshot groups {groups}, expected 000000..{SNAPSHOTS - 1:06d}")
    for s in range(SNAPSHOTS):
        base = f"/snapshots/{s:06d}"
        g = f[base]
        expect(np.isclose(float(g.attrs["time"]), 0.25 * s, rtol=0, atol=1e-15),
               f"{base}@time = {g.attrs['time']}, expected {0.25 * s}")
        expect(int(g.attrs["step"]) == 10 * s, f"{base}@step = {g.attrs['step']}, expected {10 * s}")
        position, velocity, pressure, density, ptype = expected_particles(s)
        expect_array(f, base + "/position", position)
        expect_array(f, base + "/velocity", velocity)
        expect_array(f, base + "/pressure", pressure)
        expect_array(f, base + "/density", density)
        expect_array(f, base + "/type", ptype, dtype_kind="i")
        expect(f[base + "/type"].dtype.itemsize == 1, f"{base}/type is not 8-bit")
        padded = np.concatenate([velocity, np.zeros((PARTICLES, 1))], axis=1)
        expect_array(f, base + "/velocity3", padded)


def check_probes(f):
    expect("probes" in f, "missing group /probes")
    names = [as_str(n) for n in f["probes/names"][()]]
    expect(names == PROBE_NAMES, f"/probes/names = {names}, expected {PROBE_NAMES}")
    p = np.arange(len(PROBE_NAMES), dtype=float)[:, None]
    k = np.arange(PROBE_TIMES, dtype=float)[None, :]
    expect_array(f, "/probes/positions", [[0.0, 0.5], [1.0, 0.5]])
    expect_array(f, "/probes/time", 0.1 * np.arange(PROBE_TIMES))
    expect_array(f, "/probes/pressure", 100.0 * p + k)
    expect_array(f, "/probes/head", 0.5 + p + 0.01 * k)
    d = np.arange(DIM, dtype=float)[None, None, :]
    expect_array(f, "/probes/velocity", p[:, :, None] + 0.1 * k[:, :, None] + 0.01 * d)


def check_metadata(f):
    expect("metadata" in f, "missing group /metadata")
    m = f["metadata"]
    for key, value in METADATA_STRINGS.items():
        expect(key in m.attrs, f"/metadata has no attribute {key!r}")
        got = as_str(m.attrs[key])
        expect(got == value, f"/metadata@{key} = {got!r}, expected {value!r}")
    expect(int(m.attrs["steps"]) == 20, f"/metadata@steps = {m.attrs['steps']}, expected 20")
    expect(float(m.attrs["t_end"]) == 0.5, f"/metadata@t_end = {m.attrs['t_end']}, expected 0.5")
    expect(float(m.attrs["wall_seconds"]) == 1.25,
           f"/metadata@wall_seconds = {m.attrs['wall_seconds']}, expected 1.25")
    scene = as_str(m["scene"][()])
    expect(scene == SCENE_TEXT, f"/metadata/scene = {scene!r}, expected {SCENE_TEXT!r}")
    timings = {k: float(v) for k, v in m["timings"].attrs.items()}
    expect(timings == TIMINGS, f"/metadata/timings = {timings}, expected {TIMINGS}")


# XDMF NumberType/Precision -> (numpy kind, item size)
XDMF_TYPES = {
    ("Float", 8): ("f", 8),
    ("Float", 4): ("f", 4),
    ("Int", 8): ("i", 8),
    ("Int", 4): ("i", 4),
    ("Char", 1): ("i", 1),
    ("UChar", 1): ("u", 1),
}


def check_xdmf(h5_path, f):
    xdmf_path = h5_path.with_suffix(".xdmf")
    expect(xdmf_path.exists(), f"missing XDMF file {xdmf_path}")
    try:
        root = ET.parse(xdmf_path).getroot()
    except ET.ParseError as e:
        raise Mismatch(f"{xdmf_path} is not well-formed XML: {e}") from e
    expect(root.tag == "Xdmf", f"root element <{root.tag}>, expected <Xdmf>")
    expect(root.get("Version", "").startswith("3"), f"Xdmf Version {root.get('Version')!r}, expected 3.x")
    collections = root.findall("./Domain/Grid")
    expect(len(collections) == 1, f"{len(collections)} top-level grids, expected 1 collection")
    coll = collections[0]
    expect(coll.get("GridType") == "Collection" and coll.get("CollectionType") == "Temporal",
           "top-level grid is not a temporal collection")
    grids = coll.findall("./Grid")
    expect(len(grids) == SNAPSHOTS, f"{len(grids)} grids in the collection, expected {SNAPSHOTS}")

    # Every heavy-data reference: relative, to this very file, existing, with matching shape/type.
    referenced = 0
    for item in root.iter("DataItem"):
        if item.get("Format") != "HDF":
            continue
        text = (item.text or "").strip()
        file_name, sep, dataset = text.partition(":")
        expect(sep == ":" and dataset.startswith("/"), f"bad HDF reference {text!r}")
        expect(file_name == h5_path.name,
               f"XDMF references {file_name!r}, expected the final file name {h5_path.name!r}")
        expect(dataset in f and isinstance(f[dataset], h5py.Dataset),
               f"XDMF references {dataset} which is not a dataset in {h5_path.name}")
        dims = tuple(int(x) for x in item.get("Dimensions", "").split())
        shape = f[dataset].shape
        expect(dims == shape, f"{dataset}: XDMF Dimensions {dims}, dataset shape {shape}")
        key = (item.get("NumberType", "Float"), int(item.get("Precision", "4")))
        expect(key in XDMF_TYPES, f"{dataset}: unknown XDMF number type {key}")
        kind, size = XDMF_TYPES[key]
        dtype = f[dataset].dtype
        # Integers may be declared wider than stored (type: int8 read as Int32, HDF5 converts);
        # floats must match exactly.
        size_ok = dtype.itemsize <= size if kind in "iu" else dtype.itemsize == size
        expect(dtype.kind == kind and size_ok,
               f"{dataset}: XDMF declares {key}, dataset dtype is {dtype}")
        referenced += 1

    for s, grid in enumerate(grids):
        name = f"{s:06d}"
        where = f"XDMF grid {s}"
        time = grid.find("./Time")
        expect(time is not None, f"{where} has no <Time>")
        expect(float(time.get("Value")) == float(f[f"/snapshots/{name}"].attrs["time"]),
               f"{where}: Time {time.get('Value')} differs from /snapshots/{name}@time")
        topo = grid.find("./Topology")
        expect(topo is not None and topo.get("TopologyType") == "Polyvertex",
               f"{where}: topology is not Polyvertex")
        expect(int(topo.get("NumberOfElements")) == PARTICLES,
               f"{where}: NumberOfElements {topo.get('NumberOfElements')}, expected {PARTICLES}")
        conn = topo.find("./DataItem")
        expect(conn is not None, f"{where}: Polyvertex has no connectivity")
        ids = f[conn.text.strip().partition(":")[2]][()]
        expect(np.array_equal(ids, np.arange(PARTICLES)), f"{where}: connectivity is not 0..n-1")
        geom = grid.find("./Geometry")
        expect(geom is not None and geom.get("GeometryType") == "XY",
               f"{where}: GeometryType {geom.get('GeometryType') if geom is not None else None}, "
               "expected XY for 2D")
        expect(geom.find("./DataItem").text.strip().endswith(f"/snapshots/{name}/position"),
               f"{where}: geometry does not reference /snapshots/{name}/position")
        attrs = {a.get("Name"): a for a in grid.findall("./Attribute")}
        expect(set(attrs) == {"velocity", "pressure", "density", "type"},
               f"{where}: attributes {sorted(attrs)}")
        vel = attrs["velocity"]
        expect(vel.get("AttributeType") == "Vector", f"{where}: velocity is not a Vector")
        vel_dims = tuple(int(x) for x in vel.find("./DataItem").get("Dimensions").split())
        expect(vel_dims == (PARTICLES, 3), f"{where}: velocity has dims {vel_dims}, expected 3 components")
        for scalar in ("pressure", "density", "type"):
            a = attrs[scalar]
            expect(a.get("AttributeType") == "Scalar", f"{where}: {scalar} is not a Scalar")
            expect(a.find("./DataItem").text.strip().endswith(f"/snapshots/{name}/{scalar}"),
                   f"{where}: {scalar} does not reference /snapshots/{name}/{scalar}")
        for a in attrs.values():
            expect(a.get("Center") == "Node", f"{where}: {a.get('Name')} is not node-centred")
    return referenced


def main(argv):
    if len(argv) != 2:
        print("usage: check_run_file.py PATH.h5", file=sys.stderr)
        return 2
    h5_path = Path(argv[1])
    try:
        expect(h5_path.exists(), f"{h5_path} does not exist (did RunFile.WritesSampleForPythonCheck run?)")
        expect(not Path(str(h5_path) + ".partial").exists(), f"{h5_path}.partial was left behind")
        with h5py.File(h5_path, "r") as f:
            expect(int(f.attrs.get("dim", -1)) == DIM, f"/@dim = {f.attrs.get('dim')}, expected {DIM}")
            check_snapshots(f)
            check_probes(f)
            check_metadata(f)
            referenced = check_xdmf(h5_path, f)
    except Mismatch as e:
        print(f"check_run_file: FAIL {h5_path}: {e}", file=sys.stderr)
        return 1
    except (OSError, KeyError) as e:
        print(f"check_run_file: FAIL {h5_path}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    print(f"check_run_file: OK {h5_path.name}: {SNAPSHOTS} snapshots x {PARTICLES} particles, "
          f"{len(PROBE_NAMES)} probes x {PROBE_TIMES} times, metadata, "
          f"XDMF with {referenced} dataset references")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
