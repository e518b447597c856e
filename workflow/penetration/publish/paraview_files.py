"""ParaView/OVITO files of a visual run: one VTK XML PolyData file (.vtp) per frame for the atoms
and one for the contacts, and a ParaView collection (.pvd) of each that holds the frames' times.

- grains_<step>.vtp: a vertex per atom (grains and the intruder), with Radius (m), Velocity
  (m/s), Speed (m/s), ContactForce (the sum of the contact-force magnitudes on the atom, N), Id
  and Intruder (1 for the intruder);
- contacts_<step>.vtp: the atoms' centres as points and a line per pair contact between them,
  with ForceMagnitude (N), Loaded and InChain (0/1: analysis/force_network.py) per line.

Coordinates in m, z = 0 (the bed is one layer of spheres). Arrays are stored inline as base64
binary (VTK's "binary" format, little endian, 32-bit headers), which ParaView, VTK and OVITO
read without a plug-in.
"""
from __future__ import annotations

import base64
from pathlib import Path
from typing import Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from penetration.analysis import force_network
from penetration.runtime import atomic_path

COLLECTIONS = {"grains": "grains.pvd", "contacts": "contacts.pvd"}
_VTK_TYPES = {np.dtype("float64"): "Float64", np.dtype("int64"): "Int64", np.dtype("int32"): "Int32"}


def _array(name: str, values: np.ndarray, components: int = 1) -> str:
    values = np.ascontiguousarray(values)
    raw = values.astype(values.dtype.newbyteorder("<")).tobytes()
    payload = base64.b64encode(np.uint32(len(raw)).tobytes() + raw).decode("ascii")
    return (f'<DataArray type="{_VTK_TYPES[values.dtype]}" Name={quoteattr(name)} '
            f'NumberOfComponents="{components}" format="binary">{payload}</DataArray>')


def _points(xy: np.ndarray) -> str:
    xyz = np.column_stack([xy, np.zeros(len(xy))]).astype(np.float64)
    return f"<Points>{_array('Points', xyz, 3)}</Points>"


def _cells(tag: str, connectivity: np.ndarray, per_cell: int) -> str:
    count = len(connectivity) // per_cell
    offsets = np.arange(1, count + 1, dtype=np.int64) * per_cell
    return (f"<{tag}>{_array('connectivity', connectivity.astype(np.int64))}"
            f"{_array('offsets', offsets)}</{tag}>")


def _polydata(points: int, verts: int, lines: int, body: str) -> str:
    return ('<?xml version="1.0"?>\n'
            '<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian" header_type="UInt32">\n'
            f'<PolyData><Piece NumberOfPoints="{points}" NumberOfVerts="{verts}" NumberOfLines="{lines}" '
            f'NumberOfStrips="0" NumberOfPolys="0">\n{body}\n</Piece></PolyData>\n</VTKFile>\n')


def grains_vtp(frame: force_network.Frame) -> str:
    g = frame.grains
    n = len(g)
    velocity = np.column_stack([g["vx"], g["vy"], np.zeros(n)]).astype(np.float64)
    intruder = np.zeros(n, dtype=np.int32)
    intruder[frame.intruder] = 1
    point_data = "".join([
        _array("Radius", g["radius"].to_numpy(np.float64)),
        _array("Velocity", velocity, 3),
        _array("Speed", np.hypot(g["vx"], g["vy"]).to_numpy(np.float64)),
        _array("ContactForce", force_network.grain_force_N(frame)),
        _array("Id", g["id"].to_numpy(np.int64)),
        _array("Intruder", intruder),
    ])
    body = (_points(g[["x", "y"]].to_numpy()) + _cells("Verts", np.arange(n), 1)
            + f'<PointData Scalars="Speed">{point_data}</PointData>')
    return _polydata(n, n, 0, body)


def contacts_vtp(frame: force_network.Frame, is_loaded: np.ndarray, in_chain: np.ndarray) -> str:
    g = frame.grains
    connectivity = np.column_stack([frame.first, frame.second]).ravel()
    cell_data = "".join([
        _array("ForceMagnitude", frame.force_magnitude_N.astype(np.float64)),
        _array("Loaded", is_loaded.astype(np.int32)),
        _array("InChain", in_chain.astype(np.int32)),
    ])
    body = (_points(g[["x", "y"]].to_numpy()) + _cells("Lines", connectivity, 2)
            + f'<CellData Scalars="ForceMagnitude">{cell_data}</CellData>')
    return _polydata(len(g), 0, len(frame.first), body)


def collection(entries: Sequence[tuple[float, str]]) -> str:
    """A .pvd collection of (time in s, file name) entries."""
    rows = "\n".join(f'<DataSet timestep="{time_s!r}" group="" part="0" file={quoteattr(name)}/>'
                     for time_s, name in entries)
    return ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
            f"<Collection>\n{rows}\n</Collection>\n</VTKFile>\n")


def write(frames: list[force_network.Frame], folder: str | Path, excess_factor: float,
          rest: force_network.RestState | None = None) -> dict[str, Path]:
    """Write the frames' .vtp files and the two .pvd collections into `folder` (each file
    atomically, the collections last); return the collections' paths. rest: the bed at rest that
    `Loaded` is measured from (default: the first frame, which must then be the release)."""
    folder = Path(folder)
    rest = rest or force_network.RestState.of(frames[0])
    entries: dict[str, list[tuple[float, str]]] = {"grains": [], "contacts": []}
    for frame in frames:
        is_loaded = force_network.loaded(frame, rest, excess_factor)
        in_chain = force_network.chain(frame, is_loaded)
        for kind, text in (("grains", grains_vtp(frame)), ("contacts", contacts_vtp(frame, is_loaded, in_chain))):
            name = f"{kind}_{frame.step:09d}.vtp"
            with atomic_path(folder / name) as out:
                out.write_text(text)
            entries[kind].append((frame.time_s, name))
    paths = {}
    for kind, name in COLLECTIONS.items():
        with atomic_path(folder / name) as out:
            out.write_text(collection(entries[kind]))
        paths[kind] = folder / name
    return paths
