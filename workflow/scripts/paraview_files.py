"""Snakemake adapter: the ParaView/OVITO files of a visual run (publish/paraview_files.py)."""
from pathlib import Path

from penetration.analysis import force_network
from penetration.publish import paraview_files
from penetration.runtime import logged, read_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        options, record = snakemake.params.visual, read_json(snakemake.input.record)
        every_frame = force_network.read_visual(Path(snakemake.input.record).parent, record["timestep_s"])
        frames = force_network.in_span(every_frame, options["time_span_s"])
        # Loaded is measured from the bed at rest, the release's frame, whatever the span.
        paths = paraview_files.write(frames, snakemake.output.folder, options["loaded_excess_factor"],
                                     rest=force_network.RestState.of(every_frame[0]))
        log.info("%d frames: %s", len(frames), ", ".join(str(path) for path in paths.values()))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
