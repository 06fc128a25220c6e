"""Fine-grained change events of a :class:`~btstudio.doc.document.TreeDocument`.

Views subscribe (napari style) and update only what an event names; the document never
knows its views. Every event is a small frozen dataclass.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class DocEvent:
    """Base of every document event."""


@dataclass(frozen=True)
class NodeAdded(DocEvent):
    """A subtree rooted at ``node_id`` was inserted under ``parent_id`` at ``index``."""

    parent_id: str
    index: int
    node_id: str


@dataclass(frozen=True)
class NodeRemoved(DocEvent):
    """The subtree ``node_id`` (all ids in ``subtree_ids``) left ``parent_id``."""

    parent_id: str
    index: int
    node_id: str
    subtree_ids: tuple[str, ...]


@dataclass(frozen=True)
class NodeMoved(DocEvent):
    """A subtree moved from one parent/index to another."""

    node_id: str
    old_parent: str
    old_index: int
    new_parent: str
    new_index: int


@dataclass(frozen=True)
class RootReplaced(DocEvent):
    """The root changed (wrap of the root, or its unwrap)."""

    old_root: str
    new_root: str


@dataclass(frozen=True)
class ParamChanged(DocEvent):
    """Parameter ``name`` of ``node_id`` is now ``value`` (``present`` False: removed)."""

    node_id: str
    name: str
    value: Any
    present: bool


@dataclass(frozen=True)
class NodeRenamed(DocEvent):
    """The node's id changed from ``old_id`` to ``new_id``."""

    old_id: str
    new_id: str


@dataclass(frozen=True)
class NameChanged(DocEvent):
    """The node's display name changed (``None``: defaults to the id)."""

    node_id: str
    name: str | None


@dataclass(frozen=True)
class UiChanged(DocEvent):
    """Editor data ``key`` under the node's ``ui:`` changed (position, collapsed ...)."""

    node_id: str
    key: str
    value: Any
    present: bool


@dataclass(frozen=True)
class SteeringChanged(DocEvent):
    """Steering profile ``profile`` was added, changed or removed (``present``)."""

    profile: str
    present: bool


@dataclass(frozen=True)
class MetaChanged(DocEvent):
    """The tree's ``name`` or ``description`` changed."""

    field: str
    value: Any


@dataclass(frozen=True)
class CleanChanged(DocEvent):
    """The document became saved (``clean``) or modified."""

    clean: bool


Listener = Callable[[DocEvent], None]


class EventEmitter:
    """A list of listeners called in subscription order with each event."""

    def __init__(self) -> None:
        self._listeners: list[Listener] = []

    def connect(self, listener: Listener) -> None:
        if listener not in self._listeners:
            self._listeners.append(listener)

    def disconnect(self, listener: Listener) -> None:
        if listener in self._listeners:
            self._listeners.remove(listener)

    def emit(self, event: DocEvent) -> None:
        for listener in list(self._listeners):
            listener(event)

    def __len__(self) -> int:
        return len(self._listeners)
