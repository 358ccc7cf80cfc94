"""Block-style YAML text of plain data (dicts, lists, strings, numbers, booleans,
None), without PyYAML: importing it and its resolver's regular expressions took
12 ms of a 130 ms ``dhrta_plan`` run, for one small output file.  What
``yaml.safe_load`` reads back is the data given (tested).  Strings that YAML
could read as something else (``yes``, ``1.5``, ``null``, ``a: b``, ...) are
written double-quoted, in JSON's escapes, which YAML reads the same way.
"""
from __future__ import annotations

import json
import math
import re
from typing import Any, List

__all__ = ["dump"]

_PLAIN = re.compile(r"[A-Za-z_/][A-Za-z0-9_./-]*\Z")
# words YAML 1.1 (PyYAML) reads as booleans or null
_RESERVED = {"y", "n", "yes", "no", "on", "off", "true", "false", "null"}


def _scalar(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        r = repr(v)
        # YAML 1.1 reads "1e-09" as a string: a float needs its dot
        return r.replace("e", ".0e") if "e" in r and "." not in r else r
    s = str(v)
    if _PLAIN.match(s) and s.lower() not in _RESERVED:
        return s
    return json.dumps(s)


def _lines(v: Any, indent: int, out: List[str]) -> None:
    pad = " " * indent
    if isinstance(v, dict):
        for k, x in v.items():
            key = _scalar(k)
            if isinstance(x, (dict, list)) and x:
                out.append(f"{pad}{key}:")
                _lines(x, indent + 2 if isinstance(x, dict) else indent, out)
            else:
                out.append(f"{pad}{key}: {_inline(x)}")
    else:
        for x in v:
            if isinstance(x, (dict, list)) and x:
                sub: List[str] = []
                _lines(x, 0, sub)
                out.append(f"{pad}- {sub[0]}")
                out.extend(f"{pad}  {line}" for line in sub[1:])
            else:
                out.append(f"{pad}- {_inline(x)}")


def _inline(v: Any) -> str:
    if isinstance(v, dict):
        return "{}"
    if isinstance(v, list):
        return "[]"
    return _scalar(v)


def dump(data: Any) -> str:
    """``data`` as block-style YAML text (a mapping or a sequence at the top, or one scalar)."""
    if isinstance(data, (dict, list)) and data:
        out: List[str] = []
        _lines(data, 0, out)
        return "\n".join(out) + "\n"
    return _inline(data) + "\n"
