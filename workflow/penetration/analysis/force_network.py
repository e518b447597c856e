"""The contact-force network of a drop, from its visual dump (simulation/visual.py).

A frame holds every grain and the intruder (position, velocity, radius) and every pair contact
(the two atoms, the force on the first, the overlap) at one time step. Contacts with the walls
are not in the dump (LIGGGHTS lists them apart, compute wall/gran/local), so none of the
quantities here counts them.

The network's statistics per frame:
- coordination_number: the mean number of pair contacts per grain (the intruder not averaged);
- top_decile_force_fraction: the share of the total contact force carried by the strongest
  10 % of the contacts;
- chain_depth_m: how far below the intruder's lowest point the force chain under it reaches. A
  contact is loaded when its force exceeds the force of the same pair in the bed at rest (0 for
  a pair not in contact then) by more than loaded_excess_factor times the bed's mean contact
  force at rest: gravity alone loads every contact, more so with depth, and the chain is what the
  impact adds. The chain is the set of loaded contacts connected to the intruder through loaded
  contacts; its depth is that of its deepest contact point (NaN while the intruder has none).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from penetration.runtime import MalformedFileError
from penetration.simulation.dumps import read_frames

GRAIN_COLUMNS = ("id", "type", "x", "y", "vx", "vy", "radius")
# dump local columns of in.drop's visual dump: id1 id2 periodic fx fy fz delta
CONTACT_COLUMNS = 7
TOP_FRACTION = 0.1

STATISTICS_COLUMNS = {
    "step": "LIGGGHTS time step of the frame",
    "time_s": "time since the release (s)",
    "intruder_y_m": "height of the intruder's centre (m)",
    "contacts": "pair contacts in the frame",
    "coordination_number": "mean pair contacts per grain",
    "top_decile_force_fraction": "share of the total contact force carried by the strongest 10 % of contacts",
    "max_force_N": "largest contact force (N)",
    "intruder_force_N": "sum of the contact forces on the intruder (N)",
    "loaded_contacts": "contacts whose force exceeds their force at rest by the threshold",
    "chain_contacts": "loaded contacts connected to the intruder through loaded contacts",
    "chain_depth_m": "depth of the chain's deepest contact point below the intruder's lowest point (m)",
}


@dataclass(frozen=True)
class Frame:
    """One frame of a visual dump; grains sorted by id, the intruder among them."""

    step: int
    time_s: float
    grains: pd.DataFrame        # id type x y vx vy radius (SI)
    first: np.ndarray           # contact -> row in grains of its first atom
    second: np.ndarray          # contact -> row of its second atom
    force: np.ndarray           # (contacts, 2) force on the first atom (N)
    overlap_m: np.ndarray

    @property
    def force_magnitude_N(self) -> np.ndarray:
        return np.hypot(self.force[:, 0], self.force[:, 1])

    @property
    def intruder(self) -> int:
        """Row of the intruder: the largest atom."""
        return int(np.argmax(self.grains["radius"].to_numpy()))

    def contact_points(self) -> np.ndarray:
        """(contacts, 2) the contact points, on the line of centres at each radius's share (m)."""
        xy = self.grains[["x", "y"]].to_numpy()
        r = self.grains["radius"].to_numpy()
        share = (r[self.first] / (r[self.first] + r[self.second]))[:, None]
        return xy[self.first] + share * (xy[self.second] - xy[self.first])

    def pair_keys(self) -> np.ndarray:
        """An order-free key per contact: the two atom ids."""
        ids = self.grains["id"].to_numpy()
        a, b = ids[self.first], ids[self.second]
        return np.minimum(a, b) * (ids.max() + 1) + np.maximum(a, b)


def _frame(step: int, timestep_s: float, grain_columns: list[str], grains: np.ndarray,
           contact_columns: list[str], contacts: np.ndarray, path: Path) -> Frame:
    if tuple(grain_columns) != GRAIN_COLUMNS:
        raise MalformedFileError(f"{path}: grain columns {grain_columns}, expected {GRAIN_COLUMNS}")
    if len(contact_columns) != CONTACT_COLUMNS:
        raise MalformedFileError(f"{path}: {len(contact_columns)} contact columns, expected {CONTACT_COLUMNS}")
    table = pd.DataFrame(grains, columns=GRAIN_COLUMNS).sort_values("id", kind="stable").reset_index(drop=True)
    table[["id", "type"]] = table[["id", "type"]].astype(int)
    ids = table["id"].to_numpy()
    rows = np.searchsorted(ids, contacts[:, :2].astype(int))
    if contacts.size and ((rows >= len(ids)).any() or (ids[np.minimum(rows, len(ids) - 1)] != contacts[:, :2]).any()):
        raise MalformedFileError(f"{path}: a contact at step {step} names an atom not in the frame")
    return Frame(step, step * timestep_s, table, rows[:, 0], rows[:, 1], contacts[:, 3:5], contacts[:, 6])


def read_visual(folder: str | Path, timestep_s: float) -> list[Frame]:
    """The frames of a visual run's folder (grains.dump and contacts.dump, at the same steps)."""
    folder = Path(folder)
    grains = read_frames(folder / "grains.dump")
    contacts = read_frames(folder / "contacts.dump")
    if [g[0] for g in grains] != [c[0] for c in contacts]:
        raise MalformedFileError(f"{folder}: grains.dump and contacts.dump hold frames at different steps")
    return [_frame(g[0], timestep_s, g[1], g[2], c[1], c[2].reshape(-1, CONTACT_COLUMNS), folder)
            for g, c in zip(grains, contacts)]


def grain_force_N(frame: Frame) -> np.ndarray:
    """The sum of the contact-force magnitudes on each atom (N), per row of frame.grains."""
    total = np.zeros(len(frame.grains))
    np.add.at(total, frame.first, frame.force_magnitude_N)
    np.add.at(total, frame.second, frame.force_magnitude_N)
    return total


def top_fraction_share(forces: np.ndarray, fraction: float = TOP_FRACTION) -> float:
    """The share of sum(forces) carried by the largest ceil(fraction * n) of them (NaN if none)."""
    if forces.size == 0 or forces.sum() <= 0:
        return float("nan")
    count = int(np.ceil(fraction * forces.size))
    return float(np.sort(forces)[::-1][:count].sum() / forces.sum())


def coordination_number(frame: Frame) -> float:
    """Mean pair contacts per grain, the intruder not among the grains averaged."""
    counts = np.bincount(np.concatenate([frame.first, frame.second]), minlength=len(frame.grains))
    return float(np.delete(counts, frame.intruder).mean())


@dataclass(frozen=True)
class RestState:
    """The bed at rest (the first frame, before the intruder touches it)."""

    force_by_pair: dict[int, float]
    mean_force_N: float

    @classmethod
    def of(cls, frame: Frame) -> "RestState":
        forces = frame.force_magnitude_N
        if forces.size == 0:
            raise ValueError(f"no contact in the bed at rest (step {frame.step})")
        return cls(dict(zip(frame.pair_keys().tolist(), forces.tolist())), float(forces.mean()))


def loaded(frame: Frame, rest: RestState, excess_factor: float) -> np.ndarray:
    """Whether each contact of the frame is loaded (see the module's docstring)."""
    at_rest = np.array([rest.force_by_pair.get(key, 0.0) for key in frame.pair_keys().tolist()])
    return frame.force_magnitude_N - at_rest > excess_factor * rest.mean_force_N


def chain(frame: Frame, is_loaded: np.ndarray) -> np.ndarray:
    """Whether each contact is in the chain: loaded and connected to the intruder by loaded contacts."""
    parent = np.arange(len(frame.grains))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in zip(frame.first[is_loaded].tolist(), frame.second[is_loaded].tolist()):
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[ra] = rb
    intruder = root(frame.intruder)
    return is_loaded & np.array([root(a) == intruder for a in frame.first.tolist()], dtype=bool)


def chain_depth_m(frame: Frame, in_chain: np.ndarray) -> float:
    """Depth of the chain's deepest contact point below the intruder's lowest point (m), NaN
    when the chain is empty; negative would mean the chain's contacts are all above that point."""
    if not in_chain.any():
        return float("nan")
    row = frame.grains.iloc[frame.intruder]
    bottom = row["y"] - row["radius"]
    return float(bottom - frame.contact_points()[in_chain, 1].min())


def statistics(frames: list[Frame], excess_factor: float) -> pd.DataFrame:
    """STATISTICS_COLUMNS for every frame; the first frame is the bed at rest."""
    rest = RestState.of(frames[0])
    rows = []
    for frame in frames:
        forces = frame.force_magnitude_N
        is_loaded = loaded(frame, rest, excess_factor)
        in_chain = chain(frame, is_loaded)
        on_intruder = (frame.first == frame.intruder) | (frame.second == frame.intruder)
        rows.append({
            "step": frame.step,
            "time_s": frame.time_s,
            "intruder_y_m": float(frame.grains["y"].iloc[frame.intruder]),
            "contacts": int(forces.size),
            "coordination_number": coordination_number(frame),
            "top_decile_force_fraction": top_fraction_share(forces),
            "max_force_N": float(forces.max()) if forces.size else 0.0,
            "intruder_force_N": float(forces[on_intruder].sum()),
            "loaded_contacts": int(is_loaded.sum()),
            "chain_contacts": int(in_chain.sum()),
            "chain_depth_m": chain_depth_m(frame, in_chain),
        })
    return pd.DataFrame(rows, columns=list(STATISTICS_COLUMNS))


def nearest_frame(frames: list[Frame], time_s: float) -> Frame:
    """The frame nearest to `time_s`."""
    return frames[int(np.argmin([abs(frame.time_s - time_s) for frame in frames]))]


def network_table(frame: Frame, rest: RestState, excess_factor: float) -> pd.DataFrame:
    """The contacts of one frame as line segments between the two centres (m), with their force
    (N) and whether they are loaded and in the chain: what the force-chain figure draws."""
    xy = frame.grains[["x", "y"]].to_numpy()
    is_loaded = loaded(frame, rest, excess_factor)
    return pd.DataFrame({
        "x1_m": xy[frame.first, 0], "y1_m": xy[frame.first, 1],
        "x2_m": xy[frame.second, 0], "y2_m": xy[frame.second, 1],
        "force_N": frame.force_magnitude_N,
        "loaded": is_loaded, "in_chain": chain(frame, is_loaded),
    })


# ------------------------------------------------------------- a drop's network at its instants

INSTANTS = ("early", "window_end", "deepest")


def instant_times_s(contact_time_s: float, window_s: float, deepest_time_s: float,
                    early_offset_s: float) -> dict[str, float]:
    """The force-chain figure's instants: contact + early_offset_s, the end of the feature window
    (t = window_s since the release, where y and the other features are read) and the deepest point."""
    return {"early": contact_time_s + early_offset_s, "window_end": window_s, "deepest": deepest_time_s}


def drop_network(frames: list[Frame], times_s: dict[str, float], excess_factor: float) -> tuple[pd.DataFrame, pd.DataFrame]:
    """A drop's statistics per frame, and its contacts at each instant (network_table, with the
    instant, the frame's time and the intruder's centre and radius)."""
    rest = RestState.of(frames[0])
    tables = []
    for instant, time_s in times_s.items():
        frame = nearest_frame(frames, time_s)
        row = frame.grains.iloc[frame.intruder]
        tables.append(network_table(frame, rest, excess_factor).assign(
            instant=instant, time_s=frame.time_s, intruder_x_m=row["x"], intruder_y_m=row["y"],
            intruder_radius_m=row["radius"]))
    return statistics(frames, excess_factor), pd.concat(tables, ignore_index=True)


def in_span(frames: list[Frame], span_s: tuple[float | None, float | None]) -> list[Frame]:
    """The frames with start <= t <= end (None: no bound); ValueError if none is left."""
    start, end = span_s
    kept = [frame for frame in frames
            if (start is None or frame.time_s >= start - 1e-12) and (end is None or frame.time_s <= end + 1e-12)]
    if not kept:
        raise ValueError(f"config key 'visual.time_span_s' = {list(span_s)} keeps none of the frames "
                         f"({frames[0].time_s:g} to {frames[-1].time_s:g} s)")
    return kept
