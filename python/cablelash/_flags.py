"""Keyword arguments to the command's flags: one rule for every command, so a flag the
command gains is a keyword here with no code (``zeta="0.5:2:4"`` is ``--zeta 0.5:2:4``)."""
from __future__ import annotations

import os
from typing import Any, Dict, List

#: Python spellings of flags that are not identifiers or are Python keywords.
_SPELLING = {"from_": "--from", "out": "-o", "set": "--set", "quiet": "--quiet"}
#: Flags given once per value (``set=["plant.mu=0.1", ...]`` or a dict).
_REPEATED = {"--set"}


def flag_name(key: str) -> str:
    """``moving_window`` -> ``--moving-window``; ``from_`` -> ``--from``; ``out`` -> ``-o``."""
    return _SPELLING.get(key, "--" + key.rstrip("_").replace("_", "-"))


def word(value: Any) -> str:
    """A value as the command reads it: floats in the shortest text that reads back exactly."""
    if isinstance(value, bool):
        raise TypeError("a bool is a flag, not a value")
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def to_flags(options: Dict[str, Any]) -> List[str]:
    """The command-line words of ``options`` in their order. True: the flag alone; False or
    None: left out; a list: comma-joined (``zhou_k=[0.5, 1]``), or repeated for ``set``; a
    dict for ``set``: ``KEY=VALUE`` each."""
    words: List[str] = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = flag_name(key)
        if value is True:
            words.append(flag)
        elif flag in _REPEATED:
            items = [f"{k}={word(v)}" for k, v in value.items()] if isinstance(value, dict) else (
                [value] if isinstance(value, str) else list(value))
            for item in items:
                words += [flag, word(item)]
        elif isinstance(value, (list, tuple)):
            words += [flag, ",".join(word(v) for v in value)]
        else:
            words += [flag, word(value)]
    return words
