"""Where the project's files are: one place that knows.

Data files belong to catkin packages and are found the ROS way, through rospkg
(the sourced devel or install space's ``ROS_PACKAGE_PATH``), so the same code
works from a source tree, a devel space and an install prefix:

* ``dhrta_pddl``    (``pddl/``)   the domain and the example missions;
* ``dhrta_bringup`` (``launch/``) the mission launch files and the rviz config;
* ``dhrta``         (``dhrta/``)  the allocation config and launch file.

When no ROS environment is sourced (plain ``python -m dhrta...`` from a source
tree), the packages are looked up in this source tree as a fallback.
"""
import os
import sys
from typing import Optional

#: the ``dhrta`` Python package folder (``dhrta/src/dhrta`` in the source tree)
PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: package name -> its folder below the repository root (the source-tree fallback)
SOURCE_FOLDERS = {"dhrta": "dhrta", "dhrta_msgs": "dhrta_msgs", "auv_sim": "auv_sim",
                  "dhrta_bringup": "launch", "dhrta_pddl": "pddl"}

DOMAIN_FILE = "dhrta_auv.pddl"


class PackageNotFound(RuntimeError):
    """A catkin package of the project is neither on ROS_PACKAGE_PATH nor in the source tree."""


def package_parent() -> str:
    """Folder that contains the ``dhrta`` package (for a child's PYTHONPATH)."""
    return os.path.dirname(PACKAGE_DIR)


def source_root() -> Optional[str]:
    """The repository root (the catkin source space) this code runs from, or None
    when it runs from an install space (no ``pddl/package.xml`` three levels up)."""
    root = os.path.normpath(os.path.join(PACKAGE_DIR, "..", "..", ".."))
    if os.path.isfile(os.path.join(root, "pddl", "package.xml")) and \
            os.path.isfile(os.path.join(root, "dhrta", "package.xml")):
        return root
    return None


_ROSPACK = {}


def _rospkg_path(name: str) -> Optional[str]:
    ros_path = os.environ.get("ROS_PACKAGE_PATH")
    if not ros_path:
        return None
    try:
        import rospkg
        if ros_path not in _ROSPACK:    # one crawl of ROS_PACKAGE_PATH per process
            _ROSPACK[ros_path] = rospkg.RosPack(rospkg.get_ros_paths())
        return _ROSPACK[ros_path].get_path(name)
    except Exception:   # rospkg missing, or the package not on ROS_PACKAGE_PATH
        return None


def package_path(name: str) -> str:
    """Folder of catkin package ``name``: rospkg's answer (``$(find name)``), else
    this source tree's copy.  Raises :class:`PackageNotFound`."""
    found = _rospkg_path(name)
    if found:
        return found
    root = source_root()
    if root and name in SOURCE_FOLDERS:
        path = os.path.join(root, SOURCE_FOLDERS[name])
        if os.path.isfile(os.path.join(path, "package.xml")):
            return path
    raise PackageNotFound("package %s not found: source a devel or install space (setup.bash)" % name)


def domain_file() -> str:
    """The dhrta_auv domain: ``$(find dhrta_pddl)/dhrta_auv.pddl``."""
    return os.path.join(package_path("dhrta_pddl"), DOMAIN_FILE)


def missions_dir() -> str:
    """The example missions: ``$(find dhrta_pddl)/missions``."""
    return os.path.join(package_path("dhrta_pddl"), "missions")


def launch_file(name: str) -> str:
    """A launch file of dhrta_bringup, e.g. ``mission.launch``."""
    return os.path.join(package_path("dhrta_bringup"), name)


def source_devel() -> Optional[str]:
    """This source tree's default devel space (``make build``), or None."""
    root = source_root()
    return os.path.join(root, "devel") if root else None


def venv_bin() -> Optional[str]:
    """The bin folder of the virtual environment this interpreter runs in (the one
    with the planners, made by ``make setup``), or None outside a venv."""
    if sys.prefix != getattr(sys, "base_prefix", sys.prefix):
        return os.path.join(sys.prefix, "bin")
    root = source_root()
    if root and os.path.isdir(os.path.join(root, ".venv", "bin")):
        return os.path.join(root, ".venv", "bin")
    return None
