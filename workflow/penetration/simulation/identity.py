"""What makes a settle or a drop the same simulation: the config values it reads.

The rules pass these as params (Snakemake reruns a job whose params changed), and studies key
their shared drops and beds by a digest of them (penetration/study.py), so one definition
serves both: two drops with equal settings and density are one drop, wherever they are asked for.
"""
from __future__ import annotations

import hashlib
import json

# The config sections LIGGGHTS reads: params of the settle and of the drops.
SIMULATION_SECTIONS = ("liggghts", "bed", "material", "simulation")
# Keys that mean this value when absent: a config writes them out or leaves them out alike
# (config.normalise_execution_keys removes them), so the shipped drops keep their params and digest.
ABSENT_MEANS = {"liggghts.mpi_ranks": 1, "liggghts.hooke_constants": "per_contact", "drop.shared_free_fall": False,
                "simulation.engine": "liggghts", "bed.settled_by": "liggghts"}
DIGEST_LENGTH = 12
DIGEST_PATTERN = f"[0-9a-f]{{{DIGEST_LENGTH}}}"


def canonical(value):
    """Nested dicts with sorted keys: Snakemake compares params including key order, so the
    same config written in another key order must not look changed (and rerun every drop)."""
    if isinstance(value, dict):
        return {key: canonical(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [canonical(item) for item in value]
    return value


def config_sections(config: dict, *names: str, omit=()) -> dict:
    """The named config sections, sorted; omit: dotted keys the job does not read, e.g.
    "drop.capped_drops" (a dataset policy that must not rerun the drops)."""
    sections = {name: dict(config[name]) for name in names}
    for dotted in omit:
        section, _, key = dotted.partition(".")
        sections[section].pop(key, None)
    return canonical(sections)


def drop_settings(config: dict) -> dict:
    """Everything a drop reads from the config (its density and bed come on top)."""
    return config_sections(config, *SIMULATION_SECTIONS, "drop", omit=["drop.capped_drops"])


def settle_settings(config: dict) -> dict:
    """Everything a settle reads from the config: not the drops' time step, how the drops get
    their contact constants (the settle always derives them per contact) nor the drops' engine
    (bed.settled_by says who settles), which leave a bed as it is."""
    return config_sections(config, *SIMULATION_SECTIONS,
                           omit=["simulation.drop_timestep_s", "liggghts.hooke_constants", "simulation.engine"])


def sha256_of(value) -> str:
    """The sha256 (hex) of JSON-able settings as canonical JSON: sorted keys, no spaces."""
    text = json.dumps(canonical(value), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def digest(value) -> str:
    """A short stable digest of JSON-able settings (hex, DIGEST_LENGTH characters)."""
    return sha256_of(value)[:DIGEST_LENGTH]
