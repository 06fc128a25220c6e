"""Safe, located YAML reading and atomic file writing, shared by every file format.

This is the lowest layer: trees, species and aquarium files all load through
:func:`load_located`, so every format gets the same hostile-input defences
(no aliases, bounded depth, safe tags only, strict UTF-8, no duplicate keys) and the
same ``file:line:col: message`` errors.
"""

from btstudio.yamlio.atomic import atomic_write_bytes, atomic_write_text
from btstudio.yamlio.located import Located, load_located, loads_located
from btstudio.yamlio.problem import LoadError, Problem

__all__ = [
    "Located",
    "LoadError",
    "Problem",
    "atomic_write_bytes",
    "atomic_write_text",
    "load_located",
    "loads_located",
]
