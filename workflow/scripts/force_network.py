"""Snakemake adapter: one network drop run again with the visual dump, reduced to its force
network (analysis/force_network.py); the dump itself is not kept."""
import tempfile
from pathlib import Path

from penetration.analysis import force_network
from penetration.runtime import atomic_path, logged, read_csv, write_json
from penetration.simulation import visual
from penetration.simulation.campaign import parse_density_key


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        key = snakemake.wildcards.density_key
        settings, options = snakemake.params.settings, snakemake.params.visual
        drops = read_csv(snakemake.input.drops, dtype={"density_key": str})
        row = drops.loc[drops["density_key"] == key].iloc[0]
        out = Path(snakemake.output.statistics).parent
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix=".visual-", dir=out) as tmp:
            record = visual.run(settings, parse_density_key(key), bed_folder=Path(snakemake.input.restart).parent,
                                drop_folder=Path(snakemake.input.drop_record).parent, out_folder=Path(tmp),
                                interval_s=options["network_interval_s"], log_path=Path(snakemake.log.liggghts))
            frames = force_network.read_visual(tmp, record["timestep_s"])
        times = force_network.instant_times_s(row["contact_time_kinematic_s"], snakemake.params.window_s,
                                              row["time_of_max_penetration_s"], options["early_offset_s"])
        statistics, instants = force_network.drop_network(frames, times, options["loaded_excess_factor"])
        with atomic_path(snakemake.output.statistics) as path:
            statistics.to_csv(path, index=False, float_format="%.9g")
        with atomic_path(snakemake.output.instants) as path:
            # mtime 0: the same network gives the same bytes.
            instants.to_csv(path, index=False, float_format="%.7g", compression={"method": "gzip", "mtime": 0})
        write_json(snakemake.output.record, record)
        log.info("rho = %s: %d frames; the drop itself: %s", key, len(frames), record["same_as_drop"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
