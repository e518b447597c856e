"""Snakemake adapter: the workflow's version as TeX macros (the report's title page)."""
from penetration.publish.report import Macros
from penetration.runtime import atomic_path, logged


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        macros = Macros()
        macros.add("WorkflowVersion", snakemake.params.version)
        with atomic_path(snakemake.output.tex) as tmp:
            tmp.write_text(macros.render())
        log.info("version %s", snakemake.params.version)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
