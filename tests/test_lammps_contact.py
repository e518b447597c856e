"""LIGGGHTS's Hooke table as LAMMPS commands (penetration/simulation/lammps_contact.py), read back
by hand: every pair of particle types once, each value the table's double, the walls per type;
and the LAMMPS drop's trajectory rows made LIGGGHTS's (penetration/simulation/lammps.py)."""
import re

import numpy as np
import pytest

from penetration.config import workflow_config
from penetration.simulation import contact_table as ct
from penetration.simulation import lammps_contact

pytestmark = pytest.mark.unit

MATERIAL = workflow_config({})["material"]
BODIES = ct.type_bodies([0.9e-3, 1.0e-3, 1.1e-3], 30.0, 0.01, 27.5)  # 3 classes, intruder, wall
TABLE = ct.contact_table(BODIES, MATERIAL)
LAW = re.compile(r"hooke (\S+) (\S+) tangential linear_history (\S+) (\S+) (\S+) damping mass_velocity")


def test_every_pair_of_particle_types_gets_the_tables_constants_once():
    lines = lammps_contact.pair_coeff_commands(TABLE, 0.3)
    assert lammps_contact.particle_type_count(TABLE) == 4  # the wall is no LAMMPS atom type
    pairs = [tuple(int(k) for k in line.split()[1:3]) for line in lines]
    assert pairs == [(i, j) for i in range(1, 5) for j in range(i, 5)]
    for (i, j), line in zip(pairs, lines):
        kn, gamman, kt, ratio, mu = (float(v) for v in LAW.search(line).groups())
        # Read back exactly: the engine gets the double the table holds.
        assert kn == TABLE["kn"][i - 1, j - 1] and kt == TABLE["kt"][i - 1, j - 1]
        assert gamman == TABLE["gamman"][i - 1, j - 1]
        assert ratio == 1.0 and mu == 0.3  # LIGGGHTS's gammat = gamman: the same damping in t


def test_each_particle_type_meets_each_wall_with_its_own_constants():
    lines = lammps_contact.wall_commands(TABLE, 0.3, [("side", "xplane 0.0 0.1"), ("floor", "yplane 0.0 NULL")])
    groups = [line for line in lines if line.startswith("group")]
    fixes = [line for line in lines if line.startswith("fix")]
    assert groups == [f"group type{k} type {k}" for k in range(1, 5)]
    assert len(fixes) == 8
    for k in range(1, 5):
        side, floor = (line for line in fixes if f"_type{k} type{k} " in line)
        assert side.startswith(f"fix side_type{k} type{k} wall/gran granular ") and side.endswith(" xplane 0.0 0.1")
        assert floor.endswith(" yplane 0.0 NULL")
        kn, gamman, kt, _, _ = (float(v) for v in LAW.search(side).groups())
        wall = ct.pair_constants(BODIES[k - 1], None, MATERIAL)  # R* = r, m* = m of the grain alone
        assert np.isclose(kn, wall["kn"], rtol=1e-15) and np.isclose(gamman, wall["gamman"], rtol=1e-15)
        assert kt == kn
    # The intruder's wall contact is stiffer than a grain's: its mass enters kn.
    assert float(LAW.search(fixes[-1]).group(1)) > float(LAW.search(fixes[0]).group(1))


def test_the_rows_lammps_prints_again_at_each_runs_setup_are_kept_once():
    from penetration.simulation import lammps
    text = ("step time x y vx vy omega\n0 0 0.05 0.11799568918227299 0 0 0\n# Fix print output for fix trajectory\n"
            "0 0 0.05 0.117995689182273 0 0 0\n500 0.0005 0.05 0.1179 0 -0.0049 0\n"
            "1000 0.001 0.05 0.1178 0 -0.0098 0\n1000 0.001 0.05 0.1178 0 -0.0098 0\n1500 0.0015 0.05 0.1177 0 -0.0147 0\n")
    kept = lammps.without_setup_rows(text).splitlines()
    # The deck's own t = 0 row (every digit of the release point) and each later step once, in order.
    assert kept == ["step time x y vx vy omega", "0 0 0.05 0.11799568918227299 0 0 0",
                    "# Fix print output for fix trajectory", "500 0.0005 0.05 0.1179 0 -0.0049 0",
                    "1000 0.001 0.05 0.1178 0 -0.0098 0", "1500 0.0015 0.05 0.1177 0 -0.0147 0"]
