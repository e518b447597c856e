# Figures: one rule per entry of the figure table (penetration/publish/figure_table.py), all
# run by the adapter workflow/scripts/figure.py. Every figure is written as PDF (for the LaTeX
# report) and PNG (for `snakemake --report`). A figure is added to the table, not here.
from penetration.code_inputs import module_closure
from penetration.publish.figure_table import figures_of
from penetration.publish.figure_table import SECTIONS as FIGURE_SECTIONS
from penetration.publish.figure_table import placeholders as figure_placeholders
from penetration.publish.figure_table import resolve_inputs as resolve_figure_inputs
from penetration.publish.figure_table import settings as figure_settings

FIGURES = f"{RESULTS}/figures"
# The figure table's entries this campaign draws (a LAMMPS campaign has no force network).
FIGURE_TABLE = figures_of(config)
FIGURE_LOGS = f"{RESULTS}/logs/figures"
FIGURE_DPI = config["figures"]["dpi"]
# Cluster resources of every figure job (seconds of one CPU each).
FIGURE_RESOURCES = dict(runtime=15, mem_mb=2000, cpus_per_task=1)
# The placeholders of the table's input paths and the settings a figure may ask for (its
# entry's params, which are rerun triggers), from the config.
FIGURE_PLACEHOLDERS = figure_placeholders(config, DENSITY_KEYS)
FIGURE_SETTINGS = figure_settings(config)


def figure_code(spec):
    """Code inputs: the adapter's import closure and that of the entry's drawing module (when
    it is in the package; a test's toy figure draws with a function of its own)."""
    drawing_module = spec.drawing_module()
    drawing = module_closure(drawing_module) if drawing_module.startswith("penetration.") else []
    return sorted({*script_code("figure"), *map(str, drawing)})


def figure_rst_caption(spec):
    """The caption of `snakemake --report` (report/captions/<name>.rst), if the figure has one."""
    path = os.path.join(workflow.basedir, "report", spec.rst_caption_file)
    return f"../../report/{spec.rst_caption_file}" if os.path.exists(path) else None


def figure_files(section=None, extensions=("pdf", "png")):
    return [
        f"{FIGURES}/{spec.name}.{ext}"
        for spec in FIGURE_TABLE
        if section in (None, spec.section)
        for ext in extensions
    ]


FIGURE_FILES = figure_files()
FIGURE_PDFS = figure_files(extensions=("pdf",))


for figure_spec in FIGURE_TABLE:

    rule:
        name:
            f"figure_{figure_spec.name}"
        input:
            **resolve_figure_inputs(figure_spec, RESULTS, FIGURE_PLACEHOLDERS, DENSITY_KEYS),
            code=figure_code(figure_spec),
        output:
            pdf=f"{FIGURES}/{figure_spec.name}.pdf",
            # Registered for the HTML report of `snakemake --report` (captions: report/captions/).
            png=report(
                f"{FIGURES}/{figure_spec.name}.png",
                caption=figure_rst_caption(figure_spec),
                category=FIGURE_SECTIONS[figure_spec.section],
            ),
        log:
            f"{FIGURE_LOGS}/{figure_spec.name}.log",
        resources:
            **FIGURE_RESOURCES,
        params:
            **{name: FIGURE_SETTINGS[name] for name in figure_spec.params},
            figure=figure_spec.name,
            dpi=FIGURE_DPI,
        script:
            "../scripts/figure.py"


rule figures:
    input:
        FIGURE_FILES,
