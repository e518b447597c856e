"""Snakemake adapter: open a visual run's ParaView files in OVITO and save a picture (publish/ovito_render.py)."""
from penetration.publish import ovito_render
from penetration.runtime import logged


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        seen = ovito_render.screenshot(snakemake.input.folder, snakemake.output.png)
        log.info("OVITO read %d frames; frame %d (t = %.4f s): %d particles with %s", seen["frames"], seen["frame"],
                 seen["time_s"], seen["particles"], ", ".join(seen["properties"]))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
