"""Snakemake adapter: run one drop (the campaign's or a study's) again with the visual dump (simulation/visual.py)."""
from pathlib import Path

from penetration.runtime import logged
from penetration.simulation import visual
from penetration.simulation.campaign import parse_density_key


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        record = visual.run(snakemake.params.settings, parse_density_key(snakemake.params.density_key),
                            bed_folder=Path(snakemake.input.restart).parent,
                            drop_folder=Path(snakemake.input.drop_record).parent,
                            out_folder=Path(snakemake.output.record).parent,
                            interval_s=snakemake.params.interval_s, log_path=Path(snakemake.log.liggghts))
        log.info("%d frames, %.0f s CPU; the drop itself: %s", record["frames"], record["cpu_time_s"],
                 record["same_as_drop"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
