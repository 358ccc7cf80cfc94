"""What every dhrta command line shares: ``--version`` (the dhrta package's version)."""
import argparse
import os
import xml.etree.ElementTree as ET

from dhrta.util import paths


def version() -> str:
    """The version in dhrta's package.xml (found like every other file), or "unknown"."""
    try:
        return ET.parse(os.path.join(paths.package_path("dhrta"), "package.xml")).findtext("version") or "unknown"
    except (paths.PackageNotFound, OSError, ET.ParseError):
        return "unknown"


def add_version(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``--version``: print ``PROG VERSION`` and exit 0."""
    parser.add_argument("--version", action="version", version="%(prog)s " + version())
    return parser
