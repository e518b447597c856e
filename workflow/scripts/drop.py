"""Snakemake adapter: drop the intruder of one density with LIGGGHTS (decks/in.drop) or, for
simulation.engine lammps, with LAMMPS (decks/lammps/in.drop)."""
from pathlib import Path

from penetration.simulation import engines, lammps, liggghts
from penetration.simulation.campaign import parse_density_key
from penetration.runtime import logged, read_json

OUTPUTS = ("trajectory", "blocks", "snapshot_mid", "snapshot_final", "stop")


def main(snakemake):
    with logged(snakemake.log.runner) as log:
        density = parse_density_key(snakemake.wildcards.density_key)
        if engines.engine(snakemake.params.settings) == "lammps":
            record = lammps.drop(snakemake.params.settings, density, bed_folder=Path(snakemake.input.restart).parent,
                                 outputs={key: Path(snakemake.output[key]) for key in OUTPUTS},
                                 log_path=Path(snakemake.log.liggghts))
        else:
            record = liggghts.drop(
                snakemake.params.settings,
                density_kg_m3=density,
                restart=Path(snakemake.input.restart),
                grains_csv=Path(snakemake.input.grains),
                bed_meta=read_json(snakemake.input.meta),
                outputs={key: Path(snakemake.output[key]) for key in OUTPUTS},
                log_path=Path(snakemake.log.liggghts),
                # The shared free fall the drop resumes from (drop.shared_free_fall), by its record.
                free_fall_folder=Path(snakemake.input.free_fall[0]).parent if snakemake.input.free_fall else None,
            )
        log.info("rho = %s kg/m^3: %s after %d blocks (%.1f s wall)", snakemake.wildcards.density_key,
                 record["stop_reason"], record["blocks_run"], record["wall_time_s"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
