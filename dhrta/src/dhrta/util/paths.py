"""Where the project's data files are: one place for the path arithmetic."""
import os

#: the ``dhrta`` Python package folder (``dhrta/src/dhrta`` in the source tree)
PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def package_parent() -> str:
    """Folder that contains the ``dhrta`` package (for a child's PYTHONPATH)."""
    return os.path.dirname(PACKAGE_DIR)


def source_root() -> str:
    """The repository root (the catkin source space) of this source tree."""
    return os.path.normpath(os.path.join(PACKAGE_DIR, "..", "..", ".."))
