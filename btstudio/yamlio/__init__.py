"""Safe, located YAML reading and atomic file writing, shared by every file format.

This is the lowest layer: trees, species and aquarium files all load through
:func:`load_located`, so every format gets the same hostile-input defences
(no aliases, bounded depth, safe tags only, strict UTF-8, no duplicate keys) and the
same ``file:line:col: message`` errors; and they read their fields through one checker
(:mod:`btstudio.yamlio.fields`) with one rule for numbers, against the documented
limits of :mod:`btstudio.yamlio.limits`.
"""

from btstudio.yamlio import limits
from btstudio.yamlio.atomic import atomic_write_bytes, atomic_write_text
from btstudio.yamlio.fields import FieldChecker, Section, is_number, within
from btstudio.yamlio.located import KeyPath, Located, load_located, loads_located
from btstudio.yamlio.problem import LoadError, Problem

__all__ = [
    "FieldChecker",
    "KeyPath",
    "Located",
    "LoadError",
    "Problem",
    "Section",
    "atomic_write_bytes",
    "atomic_write_text",
    "is_number",
    "limits",
    "load_located",
    "loads_located",
    "within",
]
