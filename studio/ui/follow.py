"""Views follow the open project's fine-grained signals (the document's past-tense psygnal signals,
`Project.trim_changed`, `Project.selection_moved`, ...), so each refreshes for what it shows and
nothing else: a trim drag does not recompute the selection field (ARCHITECTURE § Signals)."""
from __future__ import annotations

from collections.abc import Callable, Mapping

from PySide6.QtCore import QObject


def follow(context, view: QObject, slots: Mapping[str, Callable]) -> None:
    """Connect each project signal named in `slots` to its slot, now and for every project the
    context opens, until `view` is destroyed (the previous project's connections are dropped).
    A slot may take fewer arguments than its signal gives (psygnal passes only as many as it
    accepts)."""
    held = [None]

    def disconnect() -> None:
        if held[0] is not None:
            for name, slot in slots.items():
                getattr(held[0], name).disconnect(slot)
        held[0] = None

    def reconnect() -> None:
        disconnect()
        held[0] = context.project
        if held[0] is not None:
            for name, slot in slots.items():
                getattr(held[0], name).connect(slot)

    context.project_opened.connect(reconnect)
    view.destroyed.connect(disconnect)
    reconnect()
