"""The package modules a script runs, found by reading its imports (ast), for the rules' code inputs.

Snakemake reruns a rule when its script changes, but not when a module the script imports
changes. Each rule therefore lists the import closure of its script inside this package as
inputs; computed here rather than kept by hand, so that the list cannot drift from the code.
Every import statement counts, also one inside a function, and importing penetration.a.b also
runs penetration/__init__.py and penetration/a/__init__.py, which are listed too. The label
modules (LABEL_MODULES: the version) are left out.
"""
from __future__ import annotations

import ast
from functools import lru_cache
from pathlib import Path

PACKAGE = "penetration"
PACKAGE_DIR = Path(__file__).resolve().parent
# Modules that only label outputs and change no result (the version): no rule's code input, so a
# new version reruns nothing; a rule that prints one takes it as a parameter instead.
LABEL_MODULES = frozenset({"penetration.release"})


def module_path(module: str) -> Path | None:
    """Source file of a module of this package (its __init__.py for a sub-package), or None."""
    parts = module.split(".")
    if parts[0] != PACKAGE:
        return None
    base = PACKAGE_DIR.joinpath(*parts[1:])
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


def module_of_path(path: Path) -> str | None:
    """Dotted name of a file inside the package, or None for a file outside it (a script)."""
    try:
        relative = Path(path).resolve().relative_to(PACKAGE_DIR)
    except ValueError:
        return None
    parts = [PACKAGE, *relative.with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _parents(module: str) -> list[str]:
    parts = module.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


@lru_cache(maxsize=None)
def direct_imports(path: Path) -> frozenset[str]:
    """Modules of this package that the file at `path` imports (anywhere in the file)."""
    path = Path(path)
    own = module_of_path(path)
    is_package = path.name == "__init__.py"
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if own is None:
                    raise ValueError(f"{path}: relative import outside the package")
                anchor = own.split(".") if is_package else own.split(".")[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, *([node.module] if node.module else [])])
            else:
                base = node.module or ""
            found.add(base)
            # `from penetration.learning import models` imports the module models.
            found.update(f"{base}.{alias.name}" for alias in node.names)
    return frozenset(name for name in found if module_path(name) is not None and name not in LABEL_MODULES)


def closure(path: Path) -> list[Path]:
    """Source files of every package module that running `path` imports, parents included."""
    seen: set[str] = set()
    pending = list(direct_imports(Path(path).resolve()))
    while pending:
        module = pending.pop()
        if module in seen:
            continue
        seen.add(module)
        pending.extend(_parents(module))
        pending.extend(direct_imports(module_path(module)))
    return sorted({module_path(module) for module in seen})


def module_closure(module: str) -> list[Path]:
    """Source files that importing `module` runs: itself, its parents and its import closure."""
    path = module_path(module)
    if path is None:
        raise ValueError(f"{module} is not a module of the {PACKAGE} package")
    own = {module_path(parent) for parent in _parents(module)} | {path}
    return sorted(own | set(closure(path)))
