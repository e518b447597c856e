"""The contact table against LIGGGHTS itself: one head-on collision of two grains of different
radius classes, and of a grain with a wall, run with `hooke` (LIGGGHTS derives its constants)
and with `hooke/stiffness` reading the table of penetration/simulation/contact_table.py
(tests/decks/collision.in). The two runs must be the same run, and both must give the
configured restitution and the analytic contact time."""
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from penetration.config import workflow_config
from penetration.simulation import contact_table as ct

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

DECK = Path(__file__).resolve().parent / "decks" / "collision.in"
MATERIAL = workflow_config({})["material"]
RADII_M = (0.9e-3, 1.1e-3)  # the two grains: 10 % below and above the mean radius
DENSITY_KG_M3 = 30.0
SPEED_M_S = 0.5
TIMESTEP_S = 1e-8  # ~5000 steps in contact: the contact time to 1e-4
STEPS = 20_000


def collide(model: str, walled: bool, folder: Path) -> np.ndarray:
    """Rows (step, id, x, vx) of every step of the deck's run."""
    bodies = [ct.sphere(r, DENSITY_KG_M3) for r in RADII_M] + [None]
    table = folder / f"table_{model.replace('/', '_')}_{int(walled)}.in"
    commands = ct.property_commands(ct.contact_table(bodies, MATERIAL)) if model == "hooke/stiffness" else []
    table.write_text("\n".join(["# the contact table (hooke/stiffness only)", *commands]) + "\n")
    dump = folder / f"{table.stem}.dump"
    variables = dict(model=model, walled=int(walled), table_file=table, x1=repr(-RADII_M[0] - 1e-6),
                     d1=repr(2 * RADII_M[0]), x2=repr(RADII_M[1]), d2=repr(2 * RADII_M[1]), density=DENSITY_KG_M3,
                     speed=SPEED_M_S, timestep=TIMESTEP_S, steps=STEPS, dump_file=dump,
                     youngs_modulus=MATERIAL["youngs_modulus_Pa"], poisson_ratio=MATERIAL["poisson_ratio"],
                     restitution=MATERIAL["restitution"], friction=MATERIAL["friction"],
                     characteristic_velocity=MATERIAL["characteristic_velocity_m_s"])
    command = ["liggghts", "-in", str(DECK), "-log", str(folder / f"{table.stem}.log"), "-screen", "none"]
    for name, value in variables.items():
        command += ["-var", name, str(value)]
    result = subprocess.run(command, capture_output=True, text=True, cwd=folder)
    assert result.returncode == 0, (folder / f"{table.stem}.log").read_text()[-3000:]
    rows, step = [], None
    lines = dump.read_text().splitlines()
    for k, line in enumerate(lines):
        if line.startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
        elif line and line[0].isdigit() and len(line.split()) == 3:
            atom, x, vx = line.split()
            rows.append((step, int(atom), float(x), float(vx)))
    return np.array(rows)


@pytest.mark.parametrize("walled", [False, True], ids=["grain_on_grain", "grain_on_wall"])
def test_the_table_is_the_contact_liggghts_derives_and_gives_the_restitution(walled, tmp_path):
    if shutil.which("liggghts") is None:
        pytest.fail("liggghts is not installed: run `make setup`")
    derived, tabled = collide("hooke", walled, tmp_path), collide("hooke/stiffness", walled, tmp_path)
    assert len(derived) == len(tabled) > STEPS
    # The same run: positions equal, velocities to round-off of a reordered product.
    assert np.array_equal(derived[:, :3], tabled[:, :3])
    assert np.max(np.abs(derived[:, 3] - tabled[:, 3])) < 1e-15
    first = ct.sphere(RADII_M[0], DENSITY_KG_M3)
    one = tabled[tabled[:, 1] == 1]
    if walled:
        partner, mass = None, first.mass_kg
        relative = one[:, 3]
        overlap = RADII_M[0] + one[:, 2]
    else:
        partner = ct.sphere(RADII_M[1], DENSITY_KG_M3)
        mass = first.mass_kg * partner.mass_kg / (first.mass_kg + partner.mass_kg)
        two = tabled[tabled[:, 1] == 2]
        relative = one[:, 3] - two[:, 3]
        overlap = sum(RADII_M) - (two[:, 2] - one[:, 2])
    constants = ct.pair_constants(first, partner, MATERIAL)
    restitution = -relative[-1] / relative[0]
    assert abs(restitution / MATERIAL["restitution"] - 1) < 1e-3, restitution
    duration_s = (overlap > 0).sum() * TIMESTEP_S
    analytic_s = ct.contact_duration_s(constants["kn"], constants["gamman"], mass)
    assert abs(duration_s / analytic_s - 1) < 1e-3, (duration_s, analytic_s)
