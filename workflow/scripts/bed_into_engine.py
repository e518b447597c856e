"""Snakemake adapter: bring a bed one engine settled into the other (penetration/simulation/lammps.py):
a LIGGGHTS bed into LAMMPS (import_bed, params.into lammps) or a LAMMPS bed into LIGGGHTS
(export_bed, params.into liggghts)."""
from pathlib import Path

from penetration.simulation import lammps
from penetration.runtime import logged

BRING = {"lammps": lammps.import_bed, "liggghts": lammps.export_bed}


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        meta = BRING[snakemake.params.into](
            snakemake.params.settings,
            source_bed=Path(snakemake.input.restart).parent,
            restart_out=Path(snakemake.output.restart),
            grains_out=Path(snakemake.output.grains),
            meta_out=Path(snakemake.output.meta),
            log_path=Path(snakemake.log.engine),
        )
        log.info("bed in %s: y_sup = %.6f m (settled at %.6f m), grains moved <= %.2e m, KE = %.3e J, %.1f s wall",
                 snakemake.params.into, meta["y_sup_m"], meta["imported_y_sup_m"], meta["max_grain_displacement_m"],
                 meta["kinetic_energy_J"], meta["wall_time_s"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
