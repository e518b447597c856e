"""Shared and independent beds (penetration/simulation/beds.py) and the LIGGGHTS seeds of each bed."""
from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

from penetration.simulation import beds
from penetration.simulation import liggghts
from penetration.simulation.campaign import campaign_table
from penetration.simulation.liggghts import is_prime

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]
CAMPAIGN = {"size": 12, "density_min_kg_m3": 10.0, "density_max_kg_m3": 45.0, "seed": 20250101}


def test_bed_of_each_drop():
    table = campaign_table(CAMPAIGN)
    assert set(beds.assign_beds(table, "shared")["bed_id"]) == {0}
    assert list(beds.assign_beds(table, "per_drop")["bed_id"]) == list(range(12))
    assert list(beds.assign_beds(table, 5)["bed_id"]) == [0, 1, 2, 3, 4, 0, 1, 2, 3, 4, 0, 1]
    # the bed column does not change which densities are dropped
    pd.testing.assert_frame_equal(beds.assign_beds(table, 5).drop(columns="bed_id"), table)


@pytest.mark.parametrize("value, message", [
    (13, "more beds than the campaign's 12 drops"),
    (0, "must be 'shared', 'per_drop' or a positive integer"),
    ("each", "must be 'shared', 'per_drop' or a positive integer"),
    (True, "must be 'shared', 'per_drop' or a positive integer"),
])
def test_bad_bed_counts_are_refused_naming_the_key(value, message):
    with pytest.raises(ValueError, match=re.escape(message)) as error:
        beds.bed_count(value, 12)
    assert "campaign.beds" in str(error.value)


def test_first_drops_of_a_smaller_campaign_are_those_of_the_larger():
    # config/independent_beds.yaml relies on it: its drops are twins of the shared campaign's first
    small = campaign_table(CAMPAIGN)
    large = campaign_table(dict(CAMPAIGN, size=100))
    pd.testing.assert_frame_equal(small, large.iloc[:12])


def test_bed_folders_and_seeds():
    assert beds.bed_dir(0, 1) == "bed" and beds.bed_id_of_dir("bed") == 0
    assert beds.bed_dir(7, 30) == "beds/bed_007" and beds.bed_id_of_dir("beds/bed_007") == 7
    assert re.fullmatch(beds.BED_DIR_PATTERN, beds.bed_dir(29, 30))
    with pytest.raises(ValueError):
        beds.bed_dir(30, 30)
    with pytest.raises(ValueError):
        beds.bed_id_of_dir("beds/7")
    seed = 15485863
    assert beds.bed_seed(seed, 0, 1) == seed  # the shared bed is the paper layout's bed
    independent = [beds.bed_seed(seed, k, 30) for k in range(30)]
    assert seed not in independent and len(set(independent)) == 30  # none repeats the shared bed
    settings = {"bed": {"seed": seed, "grain_count": 2700}, "material": {"friction": 0.3}}
    one = beds.settle_settings(settings, 3, 30)
    assert one["bed"] == {"seed": seed + 4000, "grain_count": 2700} and one["material"] is settings["material"]
    assert settings["bed"]["seed"] == seed  # not modified in place
    assert beds.settle_settings(settings, 0, 1) == settings


def liggghts_seeds(bed: dict) -> list[int]:
    """Every seed one settle passes to LIGGGHTS: the insertion's, each template's, the distribution's."""
    deck = liggghts.size_classes_deck(bed)
    template_seeds = [int(s) for s in re.findall(r"particletemplate/sphere (\d+)", deck)]
    distribution_seed = int(re.search(r"numberbased (\d+)", deck).group(1))
    return [liggghts.insertion_seed(bed), *template_seeds, distribution_seed]


def test_every_bed_gets_distinct_prime_seeds_for_liggghts():
    # LIGGGHTS stops with "all the random seeds of this fix insert/* ... are different" when the
    # insertion seed equals a template's: a non-prime bed.seed used to give exactly that.
    bed = {"grain_diameter_mean_m": 0.002, "grain_diameter_relative_spread": 0.1, "size_classes": 11,
           "grain_density_kg_m3": 30.0}
    all_seeds = []
    for k in range(30):
        seeds = liggghts_seeds(dict(bed, seed=beds.bed_seed(15485863, k, 30)))
        assert len(seeds) == 13 and len(set(seeds)) == 13
        assert all(is_prime(s) and s > 10000 for s in seeds)
        all_seeds += seeds
    assert len(set(all_seeds)) == len(all_seeds)  # no two beds share a seed


def test_the_shipped_bed_keeps_its_seeds():
    # The seed fix must not change the shipped bed: its LIGGGHTS log holds the commands it ran.
    log = (REPO / "results" / "logs" / "bed" / "settle.log").read_text()
    if "particletemplate/sphere" not in log:
        pytest.skip("no shipped settle log")
    shipped = ([int(re.search(r"insert/pack seed (\d+)", log).group(1))]
               + [int(s) for s in re.findall(r"particletemplate/sphere (\d+)", log)]
               + [int(re.search(r"numberbased (\d+)", log).group(1))])
    bed = {"seed": 15485863, "grain_diameter_mean_m": 0.002, "grain_diameter_relative_spread": 0.1,
           "size_classes": 11, "grain_density_kg_m3": 30.0}
    assert liggghts_seeds(bed) == shipped
