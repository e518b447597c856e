"""Snakemake adapter: bring a LIGGGHTS-settled bed into LAMMPS (penetration/simulation/lammps.py)."""
from pathlib import Path

from penetration.simulation import lammps
from penetration.runtime import logged


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        meta = lammps.import_bed(
            snakemake.params.settings,
            source_bed=Path(snakemake.input.restart).parent,
            restart_out=Path(snakemake.output.restart),
            grains_out=Path(snakemake.output.grains),
            meta_out=Path(snakemake.output.meta),
            log_path=Path(snakemake.log.lammps),
        )
        log.info("bed in LAMMPS: y_sup = %.6f m (LIGGGHTS %.6f m), grains moved <= %.2e m, KE = %.3e J, %.1f s wall",
                 meta["y_sup_m"], meta["imported_y_sup_m"], meta["max_grain_displacement_m"], meta["kinetic_energy_J"],
                 meta["wall_time_s"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
