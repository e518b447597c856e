"""The Hooke constants per pair of atom types (penetration/simulation/contact_table.py), checked
by hand: LIGGGHTS's values for two mean grains, the restitution and contact time they give, the
wall's and the intruder's rows, and the commands that hand the table to LIGGGHTS."""
import math

import numpy as np
import pytest

from penetration.config import workflow_config
from penetration.simulation import contact_table as ct
from penetration.simulation.liggghts import size_class_radii

pytestmark = pytest.mark.unit

CONFIG = workflow_config({})
MATERIAL = CONFIG["material"]


def test_two_mean_grains_get_the_constants_liggghts_reports():
    # LIGGGHTS's hooke for two r = 1 mm EPS grains (30 kg/m^3), Y 5 MPa, nu 0.3, e 0.5, v 1 m/s,
    # as ../shared/notes/liggghts-facts.md records them: kn 258.7 N/m, gamma_n / m* 27 649 1/s.
    grain = ct.sphere(1e-3, 30.0)
    values = ct.pair_constants(grain, grain, MATERIAL)
    assert math.isclose(grain.mass_kg, 4 / 3 * math.pi * 1e-9 * 30)
    # By hand: R* = 0.5 mm, m* = m/2, Y* = Y / (2 (1 - nu^2)).
    modulus = 5e6 / (2 * (1 - 0.3 ** 2))
    kn = 16 / 15 * math.sqrt(5e-4) * modulus * (15 * grain.mass_kg / 2 / (16 * math.sqrt(5e-4) * modulus)) ** 0.2
    assert math.isclose(values["kn"], kn, rel_tol=1e-15) and values["kt"] == values["kn"]
    assert round(values["kn"], 1) == 258.7 and round(values["gamman"]) == 27649
    assert values["gammat"] == values["gamman"]


def test_the_constants_give_back_the_configured_restitution():
    for a, b in ((1e-3, 1e-3), (0.9e-3, 1.1e-3), (1e-3, 10e-3)):
        first, second = ct.sphere(a, 30.0), ct.sphere(b, 45.0)
        values = ct.pair_constants(first, second, MATERIAL)
        mass = first.mass_kg * second.mass_kg / (first.mass_kg + second.mass_kg)
        assert math.isclose(ct.restitution_of(values["kn"], values["gamman"], mass), MATERIAL["restitution"],
                            rel_tol=1e-12)
    # A grain on a wall: R* = r and m* = m of the grain alone.
    grain = ct.sphere(1e-3, 30.0)
    wall = ct.pair_constants(grain, None, MATERIAL)
    modulus = 5e6 / (2 * (1 - 0.3 ** 2))
    kn = 16 / 15 * math.sqrt(1e-3) * modulus * (15 * grain.mass_kg / (16 * math.sqrt(1e-3) * modulus)) ** 0.2
    assert math.isclose(wall["kn"], kn, rel_tol=1e-15)
    assert math.isclose(ct.restitution_of(wall["kn"], wall["gamman"], grain.mass_kg), 0.5, rel_tol=1e-12)
    # The contact lasts ~50 us for two mean grains: 50 steps of the campaign's 1 us.
    mean = ct.pair_constants(grain, grain, MATERIAL)
    assert 4.9e-5 < ct.contact_duration_s(mean["kn"], mean["gamman"], grain.mass_kg / 2) < 5.1e-5


def test_the_table_has_the_grain_classes_the_intruder_and_the_wall():
    radii = size_class_radii(CONFIG["bed"])
    bodies = ct.type_bodies(radii, 30.0, 0.01, 27.5)
    table = ct.contact_table(bodies, MATERIAL)
    n = len(radii) + 2
    assert all(table[name].shape == (n, n) and np.allclose(table[name], table[name].T, rtol=0, atol=0)
               for name in ct.PROPERTIES)
    intruder, wall = n - 2, n - 1
    assert table["kn"][0, 1] == ct.pair_constants(bodies[0], bodies[1], MATERIAL)["kn"]
    assert table["kn"][intruder, 3] == ct.pair_constants(bodies[intruder], bodies[3], MATERIAL)["kn"]
    assert table["kn"][2, wall] == ct.pair_constants(bodies[2], None, MATERIAL)["kn"]
    # The intruder's row follows its density: a heavier intruder, a stiffer (v_char) contact.
    heavier = ct.contact_table(ct.type_bodies(radii, 30.0, 0.01, 45.0), MATERIAL)
    assert (heavier["kn"][intruder, :wall] > table["kn"][intruder, :wall]).all()
    assert (heavier["kn"][:intruder, :intruder] == table["kn"][:intruder, :intruder]).all()


def test_the_commands_write_every_value_so_that_it_reads_back_exactly():
    bodies = ct.type_bodies([0.9e-3, 1.1e-3], 30.0, 0.01, 10.0)
    table = ct.contact_table(bodies, MATERIAL)
    lines = ct.property_commands(table)
    assert [line.split()[4] for line in lines] == list(ct.PROPERTIES)
    for line, name in zip(lines, ct.PROPERTIES):
        words = line.split()
        assert words[:6] == ["fix", f"table_{name}", "all", "property/global", name, "peratomtypepair"]
        assert words[6] == "4" and [float(w) for w in words[7:]] == list(table[name].ravel())
