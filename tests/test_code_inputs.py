"""Every rule lists, as code inputs, each package module its adapter runs; stages import in order.

Snakemake reruns a rule when its script changes, not when a module the script imports does, so
a module missing from a rule's inputs lets results go stale silently. The rules' lists are read
from the parsed workflow (Snakemake's API), and compared with two independent accounts of what
each adapter imports: its static import closure (ast), and the modules that importing it
actually loads (a subprocess).
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from penetration import code_inputs
from penetration.publish import figure_table

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "workflow" / "penetration"
SCRIPTS = REPO / "workflow" / "scripts"
# Stage order: a module may import its own level or an earlier one, never a later one.
LEVELS = {"runtime": 0, "code_inputs": 0, "vocabulary": 0, "simulation": 1, "analysis": 2,
          "learning": 3, "publish": 4, "operations": 5, "config": 5, "study": 5}


def _rule_code_inputs(configfile: Path, results_dir: Path) -> dict[str, tuple[Path, set[Path]]]:
    """rule name -> (its adapter, the paths its `code` input lists), from the parsed workflow,
    with a study chosen so that the rules of a study's tree (study.smk) are parsed too."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings, StorageSettings

    rules = {}
    with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
        workflow = api.workflow(
            snakefile=REPO / "Snakefile", resource_settings=ResourceSettings(),
            config_settings=ConfigSettings(configfiles=[configfile],
                                           config={"results_dir": str(results_dir), "study": "height_density"}),
            storage_settings=StorageSettings(), workdir=REPO)
        for rule in workflow._workflow.rules:
            if rule.script is None:
                continue
            script = (Path(rule.snakefile).parent / rule.script).resolve()
            listed = {Path(p).resolve() for p in rule.input.get("code", [])} if "code" in rule.input.keys() else set()
            rules[rule.name] = (script, listed)
    return rules


@pytest.fixture(scope="module")
def rules(tmp_path_factory):
    found = _rule_code_inputs(REPO / "config" / "reduced.yaml", tmp_path_factory.mktemp("results"))
    assert len(found) >= 30, f"only {len(found)} script rules found"
    return found


@pytest.fixture(scope="module")
def loaded_modules():
    """adapter path -> package files that importing it loads (each in a clean package state)."""
    probe = r"""
import importlib, importlib.util, json, sys
result = {}
for path in sys.argv[1:]:
    for name in [m for m in sys.modules if m == "penetration" or m.startswith("penetration.")]:
        del sys.modules[name]
    if path.startswith("drawing:"):
        importlib.import_module(path.removeprefix("drawing:"))
    else:
        spec = importlib.util.spec_from_file_location("adapter_under_test", path)
        spec.loader.exec_module(importlib.util.module_from_spec(spec))
    result[path] = sorted(m.__file__ for n, m in sys.modules.items()
                          if (n == "penetration" or n.startswith("penetration.")) and getattr(m, "__file__", None))
print(json.dumps(result))
"""
    scripts = sorted(str(p) for p in SCRIPTS.glob("*.py"))
    scripts += sorted({f"drawing:{spec.drawing_module()}" for spec in figure_table.FIGURES})
    out = subprocess.run([sys.executable, "-c", probe, *scripts], capture_output=True, text=True,
                         cwd=REPO, env={"PYTHONPATH": str(REPO / "workflow"), "PATH": "/usr/bin:/bin",
                                        "MPLBACKEND": "Agg"})
    assert out.returncode == 0, out.stderr
    return {(k if k.startswith("drawing:") else Path(k)): {Path(p).resolve() for p in v}
            for k, v in json.loads(out.stdout).items()}


def _expected_code(rule: str, script: Path) -> set[Path]:
    expected = set(code_inputs.closure(script))
    if script.name == "figure.py":  # the adapter of every figure imports its drawing module by name
        spec = figure_table.figure(rule.removeprefix("figure_"))
        expected |= set(code_inputs.module_closure(spec.drawing_module()))
    return expected


def test_every_script_rule_lists_the_static_import_closure_of_its_adapter(rules):
    for name, (script, listed) in rules.items():
        expected = _expected_code(name, script)
        assert listed == expected, (
            f"rule {name}: code inputs missing {sorted(str(p.relative_to(PACKAGE)) for p in expected - listed)}, "
            f"extra {sorted(str(p.relative_to(PACKAGE)) for p in listed - expected)}")


def test_every_module_an_adapter_loads_is_listed_by_its_rule(rules, loaded_modules):
    for name, (script, listed) in rules.items():
        loaded = set(loaded_modules[script])
        if script.name == "figure.py":
            loaded |= loaded_modules[f"drawing:{figure_table.figure(name.removeprefix('figure_')).drawing_module()}"]
        assert loaded, f"rule {name}: importing {script.name} loaded no package module"
        # The label modules (the version) are left out on purpose: a rule printing one has it as a param.
        labels = {code_inputs.module_path(module).resolve() for module in code_inputs.LABEL_MODULES}
        missing = loaded - listed - labels
        assert not missing, f"rule {name} ({script.name}) does not list {sorted(map(str, missing))}"


def test_a_label_module_is_no_code_input_and_every_rule_printing_it_has_it_as_a_param():
    """A new version reruns no computation (release.py is in no closure), but it does rerun what
    prints it: those rules name the version as a parameter."""
    release = code_inputs.module_path("penetration.release").resolve()
    for script in SCRIPTS.glob("*.py"):
        assert release not in {p.resolve() for p in code_inputs.closure(script)}, script.name
    rule_text = "\n".join(p.read_text() for p in (REPO / "workflow" / "rules").glob("*.smk"))
    for rule in ("data_package", "study_data_package", "tex_release"):
        body = rule_text.split(f"rule {rule}:")[1].split("\nrule ")[0]
        assert "version=VERSION" in body, f"rule {rule} does not take the version as a parameter"


def test_every_adapter_is_used_by_a_rule_and_exposes_main(rules):
    used = {script for script, _ in rules.values()}
    for script in SCRIPTS.glob("*.py"):
        assert script.resolve() in used, f"{script.name} is run by no rule (hand-run tools go in workflow/tools/)"
        assert "def main(snakemake" in script.read_text(), f"{script.name} has no main(snakemake)"


def test_simulation_rules_never_depend_on_the_vocabulary_or_later_stages(rules):
    # Editing a feature, a figure or a model must never rerun a settle or a drop (3 h of CPU).
    for name in ("settle_bed", "drop"):
        script, listed = rules[name]
        stages = {p.relative_to(PACKAGE).parts[0] for p in listed}
        assert stages <= {"__init__.py", "runtime.py", "simulation"}, f"rule {name} depends on {stages}"


def _level(path: Path) -> int:
    return LEVELS[path.relative_to(PACKAGE).with_suffix("").parts[0]]


def test_no_module_imports_a_later_stage():
    modules = [p for p in PACKAGE.rglob("*.py") if p.name != "__init__.py" or p.parent != PACKAGE]
    assert len(modules) > 25
    for path in modules:
        for imported in code_inputs.direct_imports(path):
            target = code_inputs.module_path(imported)
            if target.parent == PACKAGE and target.name == "__init__.py":
                continue
            assert _level(target) <= _level(path), (
                f"{path.relative_to(PACKAGE)} (stage {_level(path)}) imports {imported} (stage {_level(target)})")


def test_closure_follows_relative_imports_and_parent_packages(tmp_path, monkeypatch):
    # A throwaway package laid out like penetration: a relative import two levels up.
    root = tmp_path / "penetration"
    (root / "stage").mkdir(parents=True)
    (root / "__init__.py").write_text("")
    (root / "stage" / "__init__.py").write_text("")
    (root / "base.py").write_text("X = 1\n")
    (root / "stage" / "user.py").write_text("def f():\n    from ..base import X\n    return X\n")
    script = tmp_path / "adapter.py"
    script.write_text("from penetration.stage import user\n")
    monkeypatch.setattr(code_inputs, "PACKAGE_DIR", root)
    code_inputs.direct_imports.cache_clear()
    try:
        found = {p.relative_to(root).as_posix() for p in code_inputs.closure(script)}
    finally:
        code_inputs.direct_imports.cache_clear()
    assert found == {"__init__.py", "stage/__init__.py", "stage/user.py", "base.py"}


def test_parsing_the_workflow_loads_no_plotting_or_learning_library():
    # Every Snakemake start (a dry run, each cluster job) parses the rule files: keep it light.
    probe = r"""
import sys
from pathlib import Path
from snakemake.api import SnakemakeApi
from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings, StorageSettings
repo = Path(sys.argv[1])
with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
    workflow = api.workflow(snakefile=repo / "Snakefile", resource_settings=ResourceSettings(),
                            config_settings=ConfigSettings(configfiles=[repo / "config" / "reduced.yaml"],
                                                           config={"results_dir": sys.argv[2]}),
                            storage_settings=StorageSettings(), workdir=repo)
    assert len(workflow._workflow.rules) > 30  # parsed
print(" ".join(sorted({name.split(".")[0] for name in sys.modules} & {"matplotlib", "sklearn", "scipy"})))
"""
    out = subprocess.run([sys.executable, "-c", probe, str(REPO), "/tmp/unused-results"],
                         capture_output=True, text=True, env={"PYTHONPATH": str(REPO / "workflow"),
                                                              "PATH": "/usr/bin:/bin"})
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "", f"parsing the workflow imports {out.stdout.strip()}"
