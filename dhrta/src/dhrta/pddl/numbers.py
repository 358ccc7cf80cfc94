"""Numbers as PDDL text (no dependencies): the one formatter every writer of
problems, states and plans uses."""
from __future__ import annotations

from typing import Optional

__all__ = ["pddl_number"]

#: decimals kept at most (PDDL numbers are fixed point: no exponent)
MAX_DIGITS = 9


def pddl_number(value: float, digits: Optional[int] = None) -> str:
    """``value`` as a PDDL number: fixed point (PDDL has no exponent), an integer
    without a point, no trailing zeros; rounded to ``digits`` decimals when given
    (``MAX_DIGITS`` at most).  ``pddl_number(2.0) == "2"``,
    ``pddl_number(0.1 + 0.2) == "0.3"``, ``pddl_number(12.345, 1) == "12.3"``."""
    v = float(value)
    d = MAX_DIGITS if digits is None else max(0, min(int(digits), MAX_DIGITS))
    v = round(v, d)
    if v == int(v):
        return str(int(v))
    text = "%.*f" % (d, v)
    return text.rstrip("0").rstrip(".")
