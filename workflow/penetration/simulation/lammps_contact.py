"""LIGGGHTS's Hooke contact law as LAMMPS commands: `pair_style granular` per pair of atom types
and `fix wall/gran granular` per atom type, from the constants of contact_table.py (one source).

The mapping (LAMMPS 29 Sep 2021, Debian's `lmp`; its pair_granular documentation):

- normal: `hooke kn eta_n0` with `damping mass_velocity` gives F_n = kn delta - eta_n0 m* v_n,
  LIGGGHTS's hooke/stiffness with absolute_damping off when eta_n0 is the table's gamman (per
  effective mass, 1/s);
- tangential: `linear_history kt x_gamma_t mu` damps with x_gamma_t times the normal damping, so
  x_gamma_t = gammat / gamman (1: LIGGGHTS's hooke sets gammat = gamman); mu caps |F_t| at
  mu |F_n|, F_n with its damping, as in LIGGGHTS;
- walls: LAMMPS's walls are no atoms and a wall/gran fix has one set of constants, but a wall
  contact's constants depend on the grain (R* = r, m* = m). So each atom type gets its own wall
  fix, on the group of that type, with the table's entry of that type against the wall.

The atom types are the table's without the wall: the grain size classes 1..n, the intruder n + 1.
What the two engines still do differently in a sliding or rolling contact is measured by
tests/test_contact_collision.py, not assumed away here.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np


def _number(value: float) -> str:
    # repr: the value LAMMPS reads back is the double the table holds.
    return repr(float(value))


def _law(table: dict[str, np.ndarray], i: int, j: int, friction: float) -> str:
    """The granular model of the table's entry (i, j), 0-based, in pair_coeff / wall/gran syntax."""
    gamman, gammat = table["gamman"][i, j], table["gammat"][i, j]
    return (f"hooke {_number(table['kn'][i, j])} {_number(gamman)} "
            f"tangential linear_history {_number(table['kt'][i, j])} {_number(gammat / gamman)} {_number(friction)} "
            f"damping mass_velocity")


def particle_type_count(table: dict[str, np.ndarray]) -> int:
    """LAMMPS atom types of a contact table: all of its types but the last (the wall)."""
    return table["kn"].shape[0] - 1


def pair_coeff_commands(table: dict[str, np.ndarray], friction: float) -> list[str]:
    """`pair_coeff i j ...` for every pair of particle types, i <= j (LAMMPS fills j < i)."""
    types = particle_type_count(table)
    return [f"pair_coeff {i + 1} {j + 1} {_law(table, i, j, friction)}"
            for i in range(types) for j in range(i, types)]


def wall_commands(table: dict[str, np.ndarray], friction: float, walls: Sequence[tuple[str, str]]) -> list[str]:
    """A group per particle type and, for each (name, geometry) of `walls` (geometry in
    wall/gran's syntax, e.g. "xplane 0.0 0.1", "yplane 0.0 NULL"), a wall/gran fix on it with
    that type's constants against the wall."""
    wall = table["kn"].shape[0] - 1
    lines = []
    for k in range(particle_type_count(table)):
        lines.append(f"group type{k + 1} type {k + 1}")
        lines += [f"fix {name}_type{k + 1} type{k + 1} wall/gran granular {_law(table, k, wall, friction)} {geometry}"
                  for name, geometry in walls]
    return lines
