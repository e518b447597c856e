"""LIGGGHTS's Hooke contact constants as a table per pair of atom types.

LIGGGHTS 3.8's `hooke` normal model derives, for every contact at every step,

    Y* = 1 / ((1 - nu_i^2) / Y_i + (1 - nu_j^2) / Y_j)
    R* = r_i r_j / (r_i + r_j)          (a wall: r_i)
    m* = m_i m_j / (m_i + m_j)          (a wall: m_i)
    kn = 16/15 sqrt(R*) Y* (15 m* v_char^2 / (16 sqrt(R*) Y*))^(1/5),   kt = kn
    gamma_n = sqrt(4 m* kn / (1 + (pi / ln e)^2)),                      gamma_t = gamma_n

(force -gamma_n v_n: a damped spring whose restitution is e). With one material and grains of a
few radius classes these depend only on the pair of classes, so they can be given once, as
`fix property/global kn|kt|gamman|gammat peratomtypepair` tables of the `hooke/stiffness` model,
which only looks them up. That model, with absolute_damping off (the fast default), multiplies
its gamma by m*: the table holds gamma_n / m*.

Atom types of the table: the grain size classes 1..n (smallest first, as
liggghts.size_class_radii), the intruder n + 1, the walls n + 2. The intruder's row depends on
its density, so a drop writes its own table. SI units throughout.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

# The table's quantities: LIGGGHTS's property names (fix property/global <name> peratomtypepair).
PROPERTIES = ("kn", "kt", "gamman", "gammat")


@dataclass(frozen=True)
class Body:
    """A sphere in contact: its radius (m) and mass (kg)."""
    radius_m: float
    mass_kg: float


def sphere(radius_m: float, density_kg_m3: float) -> Body:
    """A sphere of that radius and density (LIGGGHTS's mass: 4/3 pi r^3 rho, also in quasi-2D)."""
    return Body(radius_m, 4.0 * math.pi / 3.0 * radius_m ** 3 * density_kg_m3)


def effective_modulus_pa(youngs_modulus_pa: float, poisson_ratio: float) -> float:
    """Y* of two bodies of the one material."""
    return 1.0 / (2.0 * (1.0 - poisson_ratio ** 2) / youngs_modulus_pa)


def pair_constants(a: Body, b: Body | None, material: dict) -> dict[str, float]:
    """kn, kt (N/m) and gamman, gammat (1/s, per effective mass) of a contact of `a` with `b`,
    or with a wall when b is None. material: the config's material section."""
    radius = a.radius_m if b is None else a.radius_m * b.radius_m / (a.radius_m + b.radius_m)
    mass = a.mass_kg if b is None else a.mass_kg * b.mass_kg / (a.mass_kg + b.mass_kg)
    modulus = effective_modulus_pa(material["youngs_modulus_Pa"], material["poisson_ratio"])
    root = math.sqrt(radius)
    velocity = material["characteristic_velocity_m_s"]
    kn = 16.0 / 15.0 * root * modulus * (15.0 * mass * velocity ** 2 / (16.0 * root * modulus)) ** 0.2
    log_restitution = math.log(material["restitution"])
    gamma = math.sqrt(4.0 * mass * kn / (1.0 + (math.pi / log_restitution) ** 2))
    return {"kn": kn, "kt": kn, "gamman": gamma / mass, "gammat": gamma / mass}


def type_bodies(grain_radii_m: Sequence[float], grain_density_kg_m3: float, intruder_radius_m: float,
                intruder_density_kg_m3: float) -> list[Body | None]:
    """The bodies of the table's atom types in order: the grain classes, the intruder, the wall (None)."""
    grains = [sphere(float(r), grain_density_kg_m3) for r in grain_radii_m]
    return [*grains, sphere(intruder_radius_m, intruder_density_kg_m3), None]


def contact_table(bodies: Sequence[Body | None], material: dict) -> dict[str, np.ndarray]:
    """PROPERTIES -> symmetric (types x types) matrix. The wall's own diagonal entry, which no
    contact uses, repeats its entry with the last body before it."""
    n = len(bodies)
    table = {name: np.zeros((n, n)) for name in PROPERTIES}
    for i, a in enumerate(bodies):
        for j, b in enumerate(bodies):
            if a is None and b is None:
                values = pair_constants(bodies[n - 2], None, material)
            else:
                first, second = (a, b) if a is not None else (b, a)
                values = pair_constants(first, second, material)
            for name in PROPERTIES:
                table[name][i, j] = values[name]
    return table


def restitution_of(kn_n_m: float, gamma_per_mass_1_s: float, mass_kg: float) -> float:
    """The restitution a linear spring-dashpot of these constants gives a head-on impact
    (m x'' = -kn x - gamma m x'): exp(-pi zeta / sqrt(1 - zeta^2)), zeta the damping ratio."""
    zeta = gamma_per_mass_1_s * mass_kg / (2.0 * math.sqrt(kn_n_m * mass_kg))
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta ** 2))


def contact_duration_s(kn_n_m: float, gamma_per_mass_1_s: float, mass_kg: float) -> float:
    """Duration of that contact: half a period of the damped oscillator."""
    omega0 = math.sqrt(kn_n_m / mass_kg)
    return math.pi / math.sqrt(omega0 ** 2 - (gamma_per_mass_1_s / 2.0) ** 2)


def property_commands(table: dict[str, np.ndarray]) -> list[str]:
    """LIGGGHTS commands giving the table to `hooke/stiffness`: one fix property/global per
    quantity, its values row by row, each written so that it reads back exactly (repr)."""
    lines = []
    for name in PROPERTIES:
        matrix = table[name]
        values = " ".join(repr(float(v)) for v in matrix.ravel())
        lines.append(f"fix table_{name} all property/global {name} peratomtypepair {matrix.shape[0]} {values}")
    return lines


def atom_type_count(size_classes: int) -> int:
    """Atom types of the table path: the grain classes, the intruder and the walls."""
    return size_classes + 2


def grain_types(grain_radii_m: Sequence[float], class_radii_m: Sequence[float]) -> np.ndarray:
    """The atom type (1..n) of each grain: the number of its size class, smallest first.

    A settled bed's grains have exactly the class radii (written from them); the grains table
    keeps 9 digits, so a grain is matched to the nearest class and refused if it is not within
    a thousandth of the spacing of the classes.
    """
    radii, classes = np.asarray(grain_radii_m, float), np.asarray(class_radii_m, float)
    nearest = np.abs(radii[:, None] - classes[None, :]).argmin(axis=1)
    spacing = np.diff(classes).min() if len(classes) > 1 else classes[0]
    off = np.abs(radii - classes[nearest])
    if off.max(initial=0.0) > 1e-3 * spacing:
        worst = int(off.argmax())
        raise ValueError(f"grain radius {radii[worst]!r} m is no size class of the bed ({list(classes)})")
    return nearest + 1


def grain_type_commands(grain_ids: Sequence[int], types: Sequence[int]) -> list[str]:
    """LIGGGHTS commands giving the restarted bed's grains their types (a group of ids per type)."""
    ids, types = np.asarray(grain_ids), np.asarray(types)
    lines = []
    for kind in sorted(set(types.tolist())):
        members = " ".join(str(int(i)) for i in np.sort(ids[types == kind]))
        lines += [f"group grain_type{kind} id {members}", f"set group grain_type{kind} type {kind}"]
    return lines


def material_commands(material: dict, types: int) -> list[str]:
    """The material properties of `types` atom types, all of the one material (the same fix ids
    as contact_hooke.in): what hooke/stiffness's friction and fix check/timestep/gran read."""
    def per_type(value):
        return " ".join([repr(float(value))] * types)

    def per_pair(value):
        return " ".join([repr(float(value))] * types ** 2)
    return [
        f"fix m1 all property/global youngsModulus peratomtype {per_type(material['youngs_modulus_Pa'])}",
        f"fix m2 all property/global poissonsRatio peratomtype {per_type(material['poisson_ratio'])}",
        f"fix m3 all property/global coefficientRestitution peratomtypepair {types} {per_pair(material['restitution'])}",
        f"fix m4 all property/global coefficientFriction peratomtypepair {types} {per_pair(material['friction'])}",
        f"fix m5 all property/global characteristicVelocity scalar {float(material['characteristic_velocity_m_s'])!r}",
    ]


def drop_table_deck(config: dict, class_radii_m: Sequence[float], density_kg_m3: float) -> str:
    """The contact_table_file of one drop (decks/contact_hooke_table.in includes it): the
    materials and the Hooke table of its atom types (grain classes of these radii, the intruder
    at this density, the walls)."""
    bed, material = config["bed"], config["material"]
    bodies = type_bodies(class_radii_m, bed["grain_density_kg_m3"], config["drop"]["intruder_radius_m"], density_kg_m3)
    lines = ["# Generated by penetration/simulation/contact_table.py from the config: materials and the",
             f"# Hooke table of {len(bodies)} atom types (grain classes, intruder at {float(density_kg_m3)!r} kg/m^3, walls)."]
    lines += material_commands(material, len(bodies)) + property_commands(contact_table(bodies, material))
    return "\n".join(lines) + "\n"
