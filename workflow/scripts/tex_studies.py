"""Snakemake adapter: generated/studies.tex, the campaign report's calls of the study sections
(penetration.publish.study_report.study_sections)."""
from penetration.publish.study_report import study_sections
from penetration.runtime import atomic_path, logged


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        with atomic_path(snakemake.output.tex) as out:
            out.write_text(study_sections(snakemake.params.studies, snakemake.params.tree))
        log.info("study sections: %s", ", ".join(f"{name} ({analysis})" for name, analysis in snakemake.params.studies)
                 or "none")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
