"""Snakemake adapter: settle the bed once, with LIGGGHTS (decks/in.settle) or, for
bed.settled_by lammps, with LAMMPS (decks/lammps/in.settle)."""
from pathlib import Path

from penetration.simulation import engines, lammps, liggghts
from penetration.runtime import logged


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        settle = lammps.settle if engines.settled_by(snakemake.params.settings) == "lammps" else liggghts.settle
        meta = settle(
            snakemake.params.settings,
            restart_out=Path(snakemake.output.restart),
            grains_out=Path(snakemake.output.grains),
            meta_out=Path(snakemake.output.meta),
            log_path=Path(snakemake.log.liggghts),
        )
        log.info("settled %d grains: y_sup = %.6f m, KE = %.3e J, packing %.3f, %.1f s wall",
                 meta["grain_count"], meta["y_sup_m"], meta["kinetic_energy_J"], meta["packing_fraction"],
                 meta["wall_time_s"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
