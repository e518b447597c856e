"""The contact law against the engines themselves: one collision of two grains of different
radius classes, and of a grain with a wall.

- LIGGGHTS with `hooke` (it derives its constants) and with `hooke/stiffness` reading the table
  of penetration/simulation/contact_table.py (tests/decks/collision.in) must be the same run.
- LAMMPS in true 2D with the table mapped by penetration/simulation/lammps_contact.py
  (tests/decks/collision_lammps.in) must give the same contact.
- Each engine must give the configured restitution and the analytic contact time.
- An oblique grain-on-grain collision that sticks (no Coulomb sliding) must rebound alike in
  both engines: the tangential spring, its damping and the torque are mapped too. When the
  contact slides the engines part (LIGGGHTS caps the spring force alone at mu F_n and drops the
  tangential damping while sliding; LAMMPS caps spring plus damping): that is measured by the
  cross-engine study, not hidden here.
"""
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from penetration.config import workflow_config
from penetration.simulation import contact_table as ct
from penetration.simulation import lammps_contact

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

DECKS = Path(__file__).resolve().parent / "decks"
MATERIAL = workflow_config({})["material"]
RADII_M = (0.9e-3, 1.1e-3)  # the two grains: 10 % below and above the mean radius
DENSITY_KG_M3 = 30.0
SPEED_M_S = 0.5
TIMESTEP_S = 1e-8  # ~5000 steps in contact: the contact time to 1e-4
STEPS = 20_000
COLUMNS = ("step", "id", "x", "y", "vx", "vy", "omegaz")
BODIES = [ct.sphere(r, DENSITY_KG_M3) for r in RADII_M] + [None]
TABLE = ct.contact_table(BODIES, MATERIAL)


def _require(binary: str) -> None:
    if shutil.which(binary) is None:
        pytest.fail(f"{binary} is not installed: run `make setup`")


def _run(command: list[str], variables: dict, log: Path) -> None:
    for name, value in variables.items():
        command += ["-var", name, str(value)]
    result = subprocess.run(command, capture_output=True, text=True, cwd=log.parent,
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert result.returncode == 0, log.read_text()[-3000:] if log.exists() else result.stdout[-3000:]


def _read_dump(dump: Path) -> np.ndarray:
    """Rows of COLUMNS, every step."""
    rows, step = [], None
    lines = dump.read_text().splitlines()
    for k, line in enumerate(lines):
        if line.startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
        elif line and line[0].isdigit() and len(line.split()) == len(COLUMNS) - 1:
            atom, *values = line.split()
            rows.append((step, int(atom), *map(float, values)))
    return np.array(rows)


def _geometry(walled: bool, offset_m: float) -> dict:
    return dict(walled=int(walled), x1=repr(-RADII_M[0] - 1e-6), d1=repr(2 * RADII_M[0]), x2=repr(RADII_M[1]),
                y2=repr(offset_m), d2=repr(2 * RADII_M[1]), density=DENSITY_KG_M3, speed=SPEED_M_S,
                timestep=TIMESTEP_S, steps=STEPS)


def collide_liggghts(model: str, walled: bool, folder: Path, offset_m: float = 0.0,
                     friction: float = MATERIAL["friction"]) -> np.ndarray:
    _require("liggghts")
    stem = f"liggghts_{model.replace('/', '_')}_{int(walled)}_{offset_m:g}"
    table = folder / f"{stem}.in"
    commands = ct.property_commands(TABLE) if model == "hooke/stiffness" else []
    table.write_text("\n".join(["# the contact table (hooke/stiffness only)", *commands]) + "\n")
    dump, log = folder / f"{stem}.dump", folder / f"{stem}.log"
    _run(["liggghts", "-in", str(DECKS / "collision.in"), "-log", str(log), "-screen", "none"],
         _geometry(walled, offset_m) | dict(
             model=model, table_file=table, dump_file=dump, youngs_modulus=MATERIAL["youngs_modulus_Pa"],
             poisson_ratio=MATERIAL["poisson_ratio"], restitution=MATERIAL["restitution"],
             friction=friction, characteristic_velocity=MATERIAL["characteristic_velocity_m_s"]), log)
    return _read_dump(dump)


def collide_lammps(walled: bool, folder: Path, offset_m: float = 0.0,
                   friction: float = MATERIAL["friction"]) -> np.ndarray:
    _require("lmp")
    stem = f"lammps_{int(walled)}_{offset_m:g}"
    table, walls = folder / f"{stem}_pairs.in", folder / f"{stem}_walls.in"
    table.write_text("\n".join(lammps_contact.pair_coeff_commands(TABLE, friction)) + "\n")
    walls.write_text("\n".join(lammps_contact.wall_commands(TABLE, friction,
                                                            [("wall", "xplane 0.0 NULL")])) + "\n")
    dump, log = folder / f"{stem}.dump", folder / f"{stem}.log"
    _run(["lmp", "-in", str(DECKS / "collision_lammps.in"), "-log", str(log), "-screen", "none"],
         _geometry(walled, offset_m) | dict(table_file=table, wall_file=walls, dump_file=dump), log)
    return _read_dump(dump)


def contact(rows: np.ndarray, walled: bool) -> dict:
    """Restitution, contact time (s) and the analytic contact time of a head-on run."""
    first = BODIES[0]
    one = rows[rows[:, 1] == 1]
    if walled:
        partner, mass = None, first.mass_kg
        relative = one[:, 4]
        overlap = RADII_M[0] + one[:, 2]
    else:
        partner = BODIES[1]
        mass = first.mass_kg * partner.mass_kg / (first.mass_kg + partner.mass_kg)
        two = rows[rows[:, 1] == 2]
        relative = one[:, 4] - two[:, 4]
        overlap = sum(RADII_M) - (two[:, 2] - one[:, 2])
    constants = ct.pair_constants(first, partner, MATERIAL)
    return {"restitution": -relative[-1] / relative[0], "duration_s": (overlap > 0).sum() * TIMESTEP_S,
            "analytic_s": ct.contact_duration_s(constants["kn"], constants["gamman"], mass)}


@pytest.mark.parametrize("walled", [False, True], ids=["grain_on_grain", "grain_on_wall"])
def test_the_table_is_the_contact_liggghts_derives_and_gives_the_restitution(walled, tmp_path):
    derived, tabled = collide_liggghts("hooke", walled, tmp_path), collide_liggghts("hooke/stiffness", walled, tmp_path)
    assert len(derived) == len(tabled) > STEPS
    # The same run: positions equal, velocities to round-off of a reordered product.
    assert np.array_equal(derived[:, :4], tabled[:, :4])
    assert np.max(np.abs(derived[:, 4] - tabled[:, 4])) < 1e-15
    found = contact(tabled, walled)
    assert abs(found["restitution"] / MATERIAL["restitution"] - 1) < 1e-3, found
    assert abs(found["duration_s"] / found["analytic_s"] - 1) < 1e-3, found


@pytest.mark.parametrize("walled", [False, True], ids=["grain_on_grain", "grain_on_wall"])
def test_lammps_with_the_mapped_table_gives_liggghts_contact(walled, tmp_path):
    lammps, liggghts = contact(collide_lammps(walled, tmp_path), walled), \
        contact(collide_liggghts("hooke/stiffness", walled, tmp_path), walled)
    assert abs(lammps["restitution"] / MATERIAL["restitution"] - 1) < 1e-3, lammps
    assert abs(lammps["duration_s"] / lammps["analytic_s"] - 1) < 1e-3, lammps
    # The bar between the engines is 1 %; head-on they agree far closer.
    assert abs(lammps["restitution"] / liggghts["restitution"] - 1) < 1e-3, (lammps, liggghts)
    assert abs(lammps["duration_s"] / liggghts["duration_s"] - 1) < 1e-3, (lammps, liggghts)


@pytest.mark.parametrize("offset", [0.1, 0.3], ids=["glancing_0.1", "glancing_0.3"])
def test_an_oblique_collision_that_sticks_rebounds_alike_in_both_engines(offset, tmp_path):
    # A friction coefficient no contact reaches: the tangential spring and damping act throughout.
    sticking, offset_m = 1.0e4, offset * sum(RADII_M)
    ends = [rows[rows[:, 0] == rows[:, 0].max()] for rows in (
        collide_liggghts("hooke/stiffness", False, tmp_path, offset_m, sticking),
        collide_lammps(False, tmp_path, offset_m, sticking))]
    liggghts, lammps = (end[:, 4:] for end in ends)  # vx, vy, omegaz of both grains after the contact
    assert np.all(np.abs(liggghts[:, 2]) > 10.0), liggghts  # they spin: the tangential force acted
    assert np.max(np.abs(lammps / liggghts - 1)) < 1e-2, (liggghts, lammps)
