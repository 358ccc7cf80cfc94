"""Dependencies that ``make setup`` / ``make build`` always provide (kairos,
dhrta_allocate, the dhrta_msgs Python modules, roslaunch): a test that needs
one is skipped when it is missing on a developer's machine, but under CI
(``CI=true``), where a missing one is a broken set-up, it fails instead."""
import functools
import importlib
import os

import pytest

CI = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def _missing(what: str) -> str:
    return "%s is missing (make setup; make build; source devel/setup.bash)" % what


def required(available: bool, what: str):
    """Decorator of a test needing ``what``: it runs when ``available``, else it is
    skipped, or fails under CI."""
    if available:
        return lambda fn: fn
    if not CI:
        return pytest.mark.skip(reason=_missing(what))

    def deco(fn):
        @functools.wraps(fn)
        def fails(*args, **kwargs):
            pytest.fail("CI: " + _missing(what))
        return fails
    return deco


def import_required(module: str, what: str):
    """``importlib.import_module(module)``; when it fails, skip the calling test, or fail it under CI."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        if CI:
            pytest.fail("CI: %s: %s" % (_missing(what), exc))
        pytest.skip(_missing(what))
