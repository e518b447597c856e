"""The workflow's version: the one place that holds it (semantic versioning, tags `v<VERSION>`).

Only labels read it (the report's title page, integrity records, data packages, `make status`),
never a computation: code_inputs.py leaves this module out of every rule's code inputs, so a
new version reruns nothing but what prints it (those rules take it as a parameter).
"""

VERSION = "1.0.0"
# The day this version was released (CITATION.cff date-released; the archive's file times).
RELEASED = "2026-12-22"
