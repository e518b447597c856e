"""The network drops together (the report's force-network section): which drops, and how the
chain under the intruder at the end of the feature window follows d_pen beside y there.

The chain (analysis/force_network.py) reaches the floor when its deepest contact point is less
than FLOOR_REACH_M above the bottom wall: two grain diameters of the paper's bed.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

FLOOR_REACH_M = 4e-3


def spread_keys(density_keys: list[str], densities: list[float], count: int) -> list[str]:
    """`count` drops evenly spread over the densities' ranks: the lightest, the heaviest and the
    rest between them (fewer when there are fewer drops)."""
    order = np.argsort(np.asarray(densities, dtype=float), kind="stable")
    picks = np.unique(np.round(np.linspace(0, len(order) - 1, min(count, len(order)))).astype(int))
    return [density_keys[i] for i in order[picks]]


def network_drops(keys: list[str], statistics: list[pd.DataFrame], drops: pd.DataFrame, features: pd.DataFrame,
                  window_s: float, intruder_radius_m: float) -> pd.DataFrame:
    """One row per network drop: density, d_pen, y at the end of the window (features.csv), and
    from its statistics at the frame nearest that time the chain's depth, the height of its
    deepest contact above the floor, the coordination number and the top-decile force share;
    the largest chain depth of the whole drop."""
    drops = drops.set_index("density_key")
    at_window = features.loc[(features["window_s"] - window_s).abs() < 1e-12].set_index("density_key")
    rows = []
    for key, table in zip(keys, statistics):
        frame = table.iloc[(table["time_s"] - window_s).abs().argmin()]
        bottom = frame["intruder_y_m"] - intruder_radius_m - frame["chain_depth_m"]
        rows.append({"density_key": key, "density_kg_m3": drops.at[key, "density_kg_m3"],
                     "penetration_depth_m": drops.at[key, "penetration_depth_m"],
                     "y_at_window_end_m": at_window.at[key, "y_m"],
                     "chain_depth_at_window_end_m": frame["chain_depth_m"],
                     "chain_bottom_height_at_window_end_m": bottom,
                     "coordination_at_window_end": frame["coordination_number"],
                     "top_decile_force_fraction_at_window_end": frame["top_decile_force_fraction"],
                     "max_chain_depth_m": table["chain_depth_m"].max()})
    return pd.DataFrame(rows)


def summary(drops: pd.DataFrame, window_s: float, early_offset_s: float) -> dict:
    """How the chain depth at the end of the window and y there follow d_pen over the network
    drops (Pearson r with penetration_depth_m, and the R^2 of a straight line), in how many drops
    the chain reaches the floor then, and the settings and drops it was read with."""
    def fit(column: str) -> dict:
        r = float(np.corrcoef(drops[column], drops["penetration_depth_m"])[0, 1])
        return {"pearson_r": r, "r_squared": r * r}

    reaching = drops["chain_bottom_height_at_window_end_m"] < FLOOR_REACH_M
    return {"drops": int(len(drops)), "chain_depth": fit("chain_depth_at_window_end_m"),
            "y_at_window_end": fit("y_at_window_end_m"),
            "chain_reaches_floor": int(reaching.sum()), "floor_reach_m": FLOOR_REACH_M,
            "window_s": window_s, "early_offset_s": early_offset_s, "keys": list(drops["density_key"])}
