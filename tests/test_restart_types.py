"""A restart copied with more atom types (penetration/simulation/restart_types.py) is the same
simulation: LIGGGHTS reads it, its grains can be retyped, and a run from it with the same
materials on every type is bit for bit the run from the original (contact history included)."""
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

from penetration.config import workflow_config
from penetration.simulation import contact_table, restart_types

DECK = Path(__file__).resolve().parent / "decks" / "restart_types.in"
MATERIAL = workflow_config({})["material"]


def liggghts(folder: Path, name: str, **variables) -> subprocess.CompletedProcess:
    command = ["liggghts", "-in", str(DECK), "-log", str(folder / f"{name}.log"), "-screen", "none"]
    for key, value in variables.items():
        command += ["-var", key, str(value)]
    return subprocess.run(command, capture_output=True, text=True, cwd=folder)


def state_after(folder: Path, restart: Path, types: int, retype: dict[int, int], name: str) -> np.ndarray:
    """Rows (id, type, x, y, vx, vy, omega_z) after 2000 more steps from `restart`."""
    (folder / f"{name}.types.in").write_text(
        "\n".join(contact_table.grain_type_commands(list(retype), list(retype.values()))) + "\n" if retype else "\n")
    (folder / f"{name}.materials.in").write_text("\n".join(contact_table.material_commands(MATERIAL, types)) + "\n")
    result = liggghts(folder, name, write=0, restart_file=restart, steps=2000, types_file=f"{name}.types.in",
                      materials_file=f"{name}.materials.in", dump_file=f"{name}.dump")
    assert result.returncode == 0, (folder / f"{name}.log").read_text()[-2000:]
    return np.loadtxt(folder / f"{name}.dump", skiprows=9)


@pytest.mark.integration
@pytest.mark.e2e
def test_a_restart_with_more_types_is_the_same_simulation(tmp_path):
    if shutil.which("liggghts") is None:
        pytest.fail("liggghts is not installed: run `make setup`")
    restart = tmp_path / "two.restart"
    written = liggghts(tmp_path, "write", write=1, restart_file=restart, steps=3000)
    assert written.returncode == 0, (tmp_path / "write.log").read_text()[-2000:]
    assert restart_types.atom_types(restart) == 2
    wider = tmp_path / "six.restart"
    restart_types.with_atom_types(restart, wider, 6)
    assert restart_types.atom_types(wider) == 6

    original = state_after(tmp_path, restart, 2, {}, "original")
    retyped = state_after(tmp_path, wider, 6, {1: 3, 2: 4, 7: 5, 20: 6}, "retyped")
    assert len(original) == 20
    assert {3, 4, 5, 6} <= set(retyped[:, 1].astype(int))
    # The grains moved (in contact, with shear history) and the two runs are one.
    assert np.abs(original[:, 4]).max() > 0
    np.testing.assert_array_equal(retyped[:, [0, 2, 3, 4, 5, 6]], original[:, [0, 2, 3, 4, 5, 6]])
    # The original restart cannot hold those types: the copy is what makes the retyping possible.
    (tmp_path / "refused.types.in").write_text("set atom 1 type 6\n")
    (tmp_path / "refused.materials.in").write_text("\n".join(contact_table.material_commands(MATERIAL, 2)) + "\n")
    refused = liggghts(tmp_path, "refused", write=0, restart_file=restart, steps=10, types_file="refused.types.in",
                       materials_file="refused.materials.in", dump_file="refused.dump")
    assert refused.returncode != 0


def _fake_restart(path: Path, ntypes: int, style: str = "granular") -> None:
    """The parts of a LIGGGHTS 3.8 restart the module reads: header, groups, type arrays, pair."""
    def string(text):
        data = text.encode() + b"\0"
        return struct.pack("i", len(data)) + data
    header = (struct.pack("i", 0) + string("Version LIGGGHTS-PUBLIC 3.8.0") + struct.pack("i", 22) + string(style)
              + struct.pack("=iq", 23, 4) + struct.pack("ii", 24, ntypes) + struct.pack("i", -1))
    groups = struct.pack("i", 1) + string("all")
    pair = struct.pack("i", 0) + string("gran") + struct.pack("q", 128)
    pair += struct.pack(f"{ntypes * (ntypes + 1) // 2}i", *[1] * (ntypes * (ntypes + 1) // 2)) + struct.pack("i", -1)
    path.write_bytes(header + groups + struct.pack("i", -1) + pair + b"ATOMS")


@pytest.mark.unit
def test_the_copy_changes_the_type_count_and_the_pair_flags_only(tmp_path):
    _fake_restart(tmp_path / "a.restart", 2)
    restart_types.with_atom_types(tmp_path / "a.restart", tmp_path / "b.restart", 5)
    _fake_restart(tmp_path / "expected.restart", 5)
    assert (tmp_path / "b.restart").read_bytes() == (tmp_path / "expected.restart").read_bytes()
    assert restart_types.atom_types(tmp_path / "b.restart") == 5


@pytest.mark.unit
@pytest.mark.parametrize("problem", ["fewer_types", "truncated", "other_style"])
def test_an_unexpected_restart_is_refused_naming_the_file(tmp_path, problem):
    source = tmp_path / "bed.restart"
    _fake_restart(source, 3, style="hybrid" if problem == "other_style" else "granular")
    if problem == "truncated":
        source.write_bytes(source.read_bytes()[:40])
    with pytest.raises(restart_types.RestartFormatError, match="bed.restart"):
        restart_types.with_atom_types(source, tmp_path / "out.restart", 2 if problem == "fewer_types" else 6)
    assert not (tmp_path / "out.restart").exists()


@pytest.mark.unit
def test_grains_get_the_type_of_their_size_class():
    classes = [0.9e-3, 1.0e-3, 1.1e-3]
    assert contact_table.grain_types([1.1e-3, 0.9e-3 + 1e-12, 1.0e-3], classes).tolist() == [3, 1, 2]
    with pytest.raises(ValueError, match="no size class"):
        contact_table.grain_types([1.05e-3], classes)
    assert contact_table.grain_type_commands([5, 3, 4], [2, 1, 2]) == [
        "group grain_type1 id 3", "set group grain_type1 type 1",
        "group grain_type2 id 4 5", "set group grain_type2 type 2"]
