"""The study analyses whose sections the campaign's report includes (config report.studies): the
TeX command of report/sections/studies.tex that reads each, and the files of a study's tree it
reads. Written by publish/study_report.py and its analysis; light, so that the workflow reads it
while it parses (rules/report.smk) without loading a plotting or learning library."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class StudySection:
    """The campaign report's section of one study analysis: the TeX command of
    report/sections/studies.tex that reads it, and the files of the study's tree it reads
    (relative to results_dir/studies/<name>/), its figure last."""
    command: str
    files: tuple[str, ...]

    @property
    def figure(self) -> str:
        return self.files[-1]


# The study analyses with a section in the campaign's report (config report.studies).
STUDY_SECTIONS = {
    "impact_scaling": StudySection("ReportStudySection", (
        "report/generated/impact_numbers.tex", "report/generated/impact_table_exponents.tex",
        "report/generated/impact_table_stopping.tex", "figures/scaling.pdf")),
    "engine_comparison": StudySection("ReportEngineSection", (
        "report/generated/engine_numbers.tex", "report/generated/engine_table_pairs.tex",
        "report/generated/engine_table_transfer.tex", "report/generated/engine_table_costs.tex",
        "figures/engines.pdf")),
}
