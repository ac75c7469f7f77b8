"""Schema versions of project.json and the chain of migrations that lifts an old file to the current one.

A migration takes the data of version v (a copy: it may change it in place) and returns the data of
version v + 1; `migrate` runs the chain and stamps each step's ``schema_version``. Register a step
with ``@migration(v)`` when the schema changes, raise `CURRENT_VERSION`, and freeze a file of the old
version under tests/data/ for its test.
"""
from __future__ import annotations

import copy
from collections.abc import Callable, Mapping
from typing import Any

from .errors import ProjectError
from .values import fail

CURRENT_VERSION = 1
"""The schema version this studio writes."""

Migration = Callable[[dict[str, Any]], dict[str, Any]]
MIGRATIONS: dict[int, Migration] = {}
"""from-version -> the step to from-version + 1. Version 1 is the first, so none are registered yet."""


def migration(from_version: int) -> Callable[[Migration], Migration]:
    """Register the step that lifts ``from_version`` data to ``from_version + 1``."""

    def register(step: Migration) -> Migration:
        if from_version in MIGRATIONS:
            raise ValueError(f"a migration from schema version {from_version} is already registered")
        MIGRATIONS[from_version] = step
        return step

    return register


def migrate(data: Any, current: int | None = None, registry: Mapping[int, Migration] | None = None) -> dict[str, Any]:
    """``data`` (any version up to ``current``, default `CURRENT_VERSION`) lifted to ``current``.

    Refuses data with no or a non-integer ``schema_version``, a version newer than ``current``, or one
    with no registered step. The input is not changed.
    """
    current = CURRENT_VERSION if current is None else current
    registry = MIGRATIONS if registry is None else registry
    if not isinstance(data, dict):
        fail("", "a JSON object at the top level", data)
    if "schema_version" not in data:
        raise ProjectError("missing (every project file states its schema version)", field="schema_version")
    version = data["schema_version"]
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        fail("schema_version", "an integer >= 1", version)
    if version > current:
        raise ProjectError(
            f"version {version} is newer than this studio can read (up to {current}); open it with a newer studio",
            field="schema_version",
        )
    data = copy.deepcopy(data)
    while version < current:
        if version not in registry:
            raise ProjectError(f"no migration from version {version} to {version + 1}", field="schema_version")
        data = registry[version](data)
        version += 1
        data["schema_version"] = version
    return data
