"""Snakemake adapter: the movie of a visual run (publish/movie.py)."""
from pathlib import Path

from penetration.analysis import force_network
from penetration.publish import movie
from penetration.runtime import logged, read_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        options, record = snakemake.params.visual, read_json(snakemake.input.record)
        frames = force_network.in_span(force_network.read_visual(Path(snakemake.input.record).parent,
                                                                 record["timestep_s"]), options["time_span_s"])
        bed = read_json(snakemake.input.bed)
        title = (f"rho = {record['density_kg_m3']:g} kg/m^3"
                 + ("" if record["same_as_drop"] else " (a chaotic neighbour of the drop: see visual.json)"))
        movie.render(frames, bed["y_sup_m"], bed["box_x_m"], snakemake.output.movie, colour_by=options["colour_by"],
                     frame_rate_hz=options["frame_rate_hz"], title=title)
        log.info("%d frames from %.1f to %.1f ms", len(frames), frames[0].time_s * 1e3, frames[-1].time_s * 1e3)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
