"""Which settled bed each drop falls on: the paper's one shared bed, or independent beds.

config `campaign.beds`:
  "shared"    one bed for every drop (the paper; its stated limitation).
  "per_drop"  a freshly settled bed for every drop of the campaign table.
  K (int)     K beds; drop i falls on bed i mod K, so each bed carries about n/K drops and the
              models split by bed (penetration.learning.models) to keep a bed's drops on one side.

The shared bed is settled with `bed.seed`. Of K > 1 beds, bed k has seed
`bed.seed + (k + 1) * BED_SEED_STRIDE`, so none of them is the shared bed again (a drop on it
would repeat its shared-bed twin exactly), and the LIGGGHTS seeds of one bed (the ~12 primes just
above its seed, spanning a few hundred) never coincide with another bed's. Drops outside the campaign table (the extra
extrapolation drops of the beyond-the-paper study) fall on bed 0.
"""
from __future__ import annotations

import re

import pandas as pd


BED_SEED_STRIDE = 1000
SHARED_BED_DIR = "bed"
# Folders of the beds relative to results_dir: "bed" (shared) or "beds/bed_007".
BED_DIR_PATTERN = r"bed|beds/bed_[0-9]{3}"


def bed_count(beds: str | int, drop_count: int) -> int:
    """Number of distinct beds of a campaign of `drop_count` drops (validated: 1 <= K <= n)."""
    if beds == "shared":
        return 1
    if beds == "per_drop":
        return drop_count
    if isinstance(beds, bool) or not isinstance(beds, int) or beds < 1:
        raise ValueError(f"config key 'campaign.beds' must be 'shared', 'per_drop' or a positive integer, got {beds!r}")
    if beds > drop_count:
        raise ValueError(f"config key 'campaign.beds' = {beds}: more beds than the campaign's {drop_count} drops "
                         "(use 'per_drop' for one bed each)")
    return beds


def assign_beds(campaign: pd.DataFrame, beds: str | int) -> pd.DataFrame:
    """The campaign table with a bed_id column: drop i on bed i mod K (all 0 for a shared bed)."""
    count = bed_count(beds, len(campaign))
    return campaign.assign(bed_id=(campaign["drop_id"].astype(int) % count).astype(int))


def bed_seed(base_seed: int, bed_id: int, count: int) -> int:
    """Settle seed of bed `bed_id` of `count` beds; a shared bed keeps the configured seed."""
    if count == 1:
        return int(base_seed)
    return int(base_seed) + (int(bed_id) + 1) * BED_SEED_STRIDE


def bed_dir(bed_id: int, count: int) -> str:
    """Folder of a bed relative to results_dir: the shared bed keeps the paper layout's `bed`."""
    if count == 1:
        if bed_id != 0:
            raise ValueError(f"a shared bed has id 0, not {bed_id}")
        return SHARED_BED_DIR
    if not 0 <= bed_id < count:
        raise ValueError(f"bed id {bed_id} outside 0..{count - 1}")
    return f"beds/bed_{bed_id:03d}"


def bed_id_of_dir(folder: str) -> int:
    """Inverse of bed_dir: 'bed' -> 0, 'beds/bed_007' -> 7."""
    if folder == SHARED_BED_DIR:
        return 0
    match = re.fullmatch(r"beds/bed_([0-9]{3})", folder)
    if not match:
        raise ValueError(f"{folder!r} is not a bed folder ('bed' or 'beds/bed_NNN')")
    return int(match.group(1))


def settle_settings(settings: dict, bed_id: int, count: int) -> dict:
    """Settle settings of one bed of `count`: the shared settings with the bed's own seed."""
    bed = dict(settings["bed"], seed=bed_seed(settings["bed"]["seed"], bed_id, count))
    return {**settings, "bed": bed}
