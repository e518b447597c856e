# Shared set-up of every rule file: config validation, the campaign's densities, helpers.
import os
import signal
import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

PACKAGE_PARENT = Path(workflow.basedir) / "workflow"
# Scripts run in their own interpreter: give them the package through PYTHONPATH.
sys.path.insert(0, str(PACKAGE_PARENT))
os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(PACKAGE_PARENT), os.environ.get("PYTHONPATH")]))

from penetration.code_inputs import closure as import_closure
from penetration.simulation.beds import BED_DIR_PATTERN, assign_beds, bed_dir, bed_id_of_dir
from penetration.runtime import RECORD_NAME, SET_ASIDE_RECORD_NAME
from penetration.simulation.records import DROP_FILES, bed_damage, record_state
from penetration.simulation.beds import settle_settings as settle_settings_of_bed
from penetration.simulation.campaign import DENSITY_KEY_PATTERN, campaign_table
from penetration.simulation.cluster import simulation_resources
from penetration.simulation.liggghts import shared_free_fall
from penetration.config import check_consistency, normalise_execution_keys
from penetration.simulation import engines, identity
from penetration.simulation.identity import canonical
from penetration.config import validate as validate_config
from penetration.publish.data_package import PACKAGE_FILE as DATA_PACKAGE_FILE
from penetration.release import VERSION

# A closed terminal sends SIGHUP, which would end Snakemake at once and leave its lock behind:
# treat it as SIGTERM, on which Snakemake stops its jobs and removes the lock.
if workflow.is_main_process:
    signal.signal(signal.SIGHUP, lambda signum, frame: os.kill(os.getpid(), signal.SIGTERM))

# One line per bad key, naming it (penetration/config.py), before Snakemake's own validation,
# which fills the defaults but reports a schema error as a multi-line dump of the schema.
# `--config study=<name>` chooses a study (study.smk); it is not a key of the campaign's config.
STUDY_NAME = config.pop("study", None)
# `--config movie=<density key>` (`make movie RHO=<key>`) asks for that drop's movie and files (visual.smk).
MOVIE_REQUEST = config.pop("movie", None)
validate_config(config)
validate(config, schema="../schemas/config.schema.yaml")
check_consistency(config)
normalise_execution_keys(config)

RESULTS = config["results_dir"]
DECKS = Path(workflow.basedir) / "decks"
SCRIPTS = PACKAGE_PARENT / "scripts"
CAMPAIGN = assign_beds(campaign_table(config["campaign"]), config["campaign"]["beds"])
DENSITY_KEYS = list(CAMPAIGN["density_key"])
BED_COUNT = int(CAMPAIGN["bed_id"].max()) + 1
# Folders of the settled beds under RESULTS ("bed" for the paper's shared bed).
BED_DIRS = [bed_dir(k, BED_COUNT) for k in range(BED_COUNT)]
BED_OF_KEY = dict(zip(CAMPAIGN["density_key"], CAMPAIGN["bed_id"]))
# Folders of the beds the drops read (penetration/simulation/engines.py): the settled beds, or,
# for LAMMPS drops on LIGGGHTS beds, those beds brought into LAMMPS (<bed>/lammps, rule import_bed).
DROP_BED_DIRS = [engines.drop_bed_folder(folder, config) for folder in BED_DIRS]


def refuse_damaged_bed(folder):
    """WorkflowError if the bed in RESULTS/<folder> differs from its record (or has none)."""
    damage = bed_damage(Path(RESULTS) / folder)
    if damage:
        raise WorkflowError(
            f"damaged bed: {damage}. No job was started. To settle it again, delete "
            f"{RESULTS}/{folder}/ and rerun (the settle is seeded, so the same bed comes back; "
            f"the drops on it then rerun too)."
        )


# A damaged bed is refused before any job is planned: Snakemake would re-settle it and delete
# every finished drop on it (simulation/records.py). Only while planning: a cluster job parses
# this file too, and may do so while another job is moving a new bed's files into place.
for _bed_dir in BED_DIRS if workflow.is_main_process else []:
    refuse_damaged_bed(_bed_dir)
# A finished drop whose files differ from its integrity record is run again, alone: its record
# (an output of the drop) is set aside as integrity.json.damaged, so Snakemake finds it missing
# and plans that drop; the readers still check the files against it. Nothing is moved or
# deleted but the record, which goes back if the files are restored before the drop runs. A
# drop with every output but no record is refused: it predates the records (`make records`)
# or its record was deleted.
_unrecorded = []
_drop_folders = [*Path(RESULTS, "drops").glob("rho_*"), *Path(RESULTS, "store", "drops").glob("rho_*")]
for _folder in sorted(_drop_folders) if workflow.is_main_process else []:
    _state, _differences = record_state(_folder, DROP_FILES)
    _record, _set_aside = _folder / RECORD_NAME, _folder / SET_ASIDE_RECORD_NAME
    if _state == "differs":
        print(f"damaged drop {_folder.name}: {_differences[0]}; it is run again", file=sys.stderr)
        if _record.exists():
            os.replace(_record, _set_aside)
    elif _state == "matches" and _set_aside.exists() and not _record.exists():
        os.replace(_set_aside, _record)
    elif _state == "unrecorded":
        _unrecorded.append(_folder.relative_to(RESULTS).as_posix())
if _unrecorded:
    raise WorkflowError(
        f"{len(_unrecorded)} finished drops have no integrity record ({', '.join(_unrecorded[:3])}"
        f"{', ...' if len(_unrecorded) > 3 else ''} in {RESULTS}/). No job was started. If their files are "
        f"the drops' own, `make records CONFIG=<this config>` records them; otherwise delete those folders to rerun them."
    )
MAIN_WINDOW_MS = round(config["features"]["main_window_s"] * 1000)

# Shared free falls (drop.shared_free_fall, rule free_fall): "<bed folder>/free_falls/<digest>"
# under RESULTS -> the drop settings it runs with; filled for the campaign here, for a study's
# store drops in store.smk.
FREE_FALLS = {}


def free_fall_record(bed_folder, settings):
    """The integrity record of the shared free fall of drops with these settings on that bed, as
    a one-file input list ([] for drops that fall on their own); registers it for rule free_fall."""
    if not shared_free_fall(settings):
        return []
    folder = f"{bed_folder}/free_falls/{identity.digest(settings)}"
    FREE_FALLS[folder] = settings
    return [f"{RESULTS}/{folder}/{RECORD_NAME}"]


CAMPAIGN_FREE_FALLS = {
    folder: free_fall_record(engines.drop_bed_folder(folder, config), identity.drop_settings(config))
    for folder in BED_DIRS
}


def heavier_first(wildcards):
    """Priority of a drop job: its intruder density (kg/m^3). A heavier intruder sinks longer
    before the stop rule ends its drop (the report's cost table), so the longest drops start
    first and the cores stay busy to the end instead of one waiting for a last long drop."""
    return float(wildcards.density_key)


def bed_of_drop(wildcards):
    """Folder of the bed a drop falls on; drops outside the campaign table use bed 0."""
    return BED_DIRS[BED_OF_KEY.get(wildcards.density_key, 0)]


def drop_bed_file(name):
    """Input function of the drop rule: one file of the bed the drop falls on (as its engine reads it)."""
    return lambda wildcards: f"{RESULTS}/{engines.drop_bed_folder(bed_of_drop(wildcards), config)}/{name}"


# The decks each engine's settle and drop read: a change of one engine's decks reruns its runs only.
LIGGGHTS_SETTLE_DECKS = [DECKS / "in.settle", DECKS / "common.in", DECKS / "contact_hooke.in"]
LIGGGHTS_DROP_DECKS = [
    DECKS / "in.drop",
    DECKS / "common.in",
    DECKS / "contact_hooke.in",
    DECKS / "contact_hooke_table.in",
]
LAMMPS_SETTLE_DECKS = [DECKS / "lammps" / "in.settle", DECKS / "lammps" / "common.in"]
LAMMPS_IMPORT_DECKS = [DECKS / "lammps" / "export_liggghts_bed.in", *LAMMPS_SETTLE_DECKS]
LAMMPS_DROP_DECKS = [DECKS / "lammps" / "in.drop", DECKS / "lammps" / "common.in"]
LIGGGHTS_EXPORT_DECKS = [
    DECKS / "lammps" / "export_bed.in",
    DECKS / "in.import_bed",
    DECKS / "common.in",
    DECKS / "contact_hooke.in",
]


def settle_decks(settings):
    return LAMMPS_SETTLE_DECKS if engines.settled_by(settings) == "lammps" else LIGGGHTS_SETTLE_DECKS


def drop_decks(settings):
    return LAMMPS_DROP_DECKS if engines.engine(settings) == "lammps" else LIGGGHTS_DROP_DECKS


def script_code(name):
    """Code inputs of the rule whose adapter is workflow/scripts/<name>.py: every package module
    it imports, found from its import statements (penetration/code_inputs.py), since Snakemake
    reruns a rule when its script changes but not when a module the script imports does."""
    return [str(path) for path in import_closure(SCRIPTS / f"{name}.py")]


# Where and how the engine runs, not what it computes: left out of the settings a rule quotes.
ENGINE_EXECUTION_KEYS = ["liggghts.executable", "liggghts.mpirun", "liggghts.mpi_ranks"]
# The config sections that make the dataset (its data package's provenance hashes them).
DATASET_SECTIONS = ["bed", "material", "simulation", "drop", "campaign", "features", "liggghts"]


def config_sections(*names, omit=()):
    """The named config sections, passed as params so that a change to them reruns the rule
    (penetration/simulation/identity.py); omit: dotted keys the rule does not use."""
    return identity.config_sections(config, *names, omit=omit)


def window_ms(window_s):
    return round(window_s * 1000)


def imported_bed_settings(bed_folder):
    """Params of import_bed and export_bed: the settle settings of the bed in RESULTS/<bed_folder> (a
    campaign bed, or a study's store bed, STORE_BED_SETTINGS in store.smk)."""
    if bed_folder.startswith("store/beds/"):
        return STORE_BED_SETTINGS[os.path.basename(bed_folder)]
    return settle_settings_of_bed(identity.settle_settings(config), bed_id_of_dir(bed_folder), BED_COUNT)


def settle_settings(wildcards):
    """Params of settle_bed: the simulation sections (not the drops' time step, which does not
    change a bed) with the bed's own seed (a shared bed keeps bed.seed, penetration/simulation/beds.py)."""
    return settle_settings_of_bed(
        identity.settle_settings(config), bed_id_of_dir(wildcards.bed_dir), BED_COUNT
    )


wildcard_constraints:
    density_key=DENSITY_KEY_PATTERN,
    bed_dir=BED_DIR_PATTERN,
