"""Snakemake adapter: the intruder's fall before its first contact, shared by drops (decks/in.drop stage 1)."""
from pathlib import Path

from penetration.simulation import liggghts
from penetration.runtime import logged, read_json


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        meta = liggghts.free_fall(
            snakemake.params.settings,
            restart=Path(snakemake.input.restart),
            grains_csv=Path(snakemake.input.grains),
            bed_meta=read_json(snakemake.input.meta),
            folder=Path(snakemake.output.integrity).parent,
            log_path=Path(snakemake.log.liggghts),
        )
        log.info("free fall to step %d (%.4f s; first contact possible at %.4f s), %.1f s wall", meta["steps"],
                 meta["physical_time_s"], meta["first_contact_time_s"], meta["wall_time_s"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
