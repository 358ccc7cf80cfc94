"""The one command-line vocabulary of every dhrta tool, in one place.

* ``--version``: ``PROG VERSION`` (dhrta's package.xml), exit 0.
* ``--out DIR``: always a folder; the tool creates it and says what it writes there.
* ``--timeout S``: always the *planning budget*: wall-clock seconds for planning one
  whole problem (every robot of it), see :data:`TIMEOUT_MEANING`.  A wall-clock
  limit of a whole mission run is ``--run-timeout``.
* ``--json``: the tool's summary as one JSON object, the last line of stdout.
* The exit statuses are listed at the end of every ``--help`` (:func:`exit_status`).
* roslaunch/rosrun remappings (``__name:=x``, ``__log:=...``) are ignored (:func:`parse`).
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET
from typing import Optional, Sequence, Tuple

from dhrta.util import paths

# The exit statuses of every dhrta tool and node, one table: a tool returns only
# these, and lists the ones it uses at the end of its --help (:func:`exit_codes`).
EXIT_OK = 0            #: success (a mission: every goal achieved)
EXIT_FAILED = 1        #: the run failed: a mission with a goal not achieved, no report, a tool that failed
EXIT_BAD_INPUT = 2     #: bad usage or bad input, refused before anything ran (argparse's own status)
EXIT_PARTIAL = 3       #: a partial result: some of the work done and written, not all
EXIT_TIMEOUT = 124     #: a wall-clock limit passed (as timeout(1))
EXIT_INTERRUPTED = 130  #: stopped by SIGINT or SIGTERM (128 + SIGINT, as a shell reports Ctrl-C)
EXIT_USAGE = EXIT_BAD_INPUT    # the older name

USAGE_TEXT = "bad usage or bad input (the message names the file, line and field)"

#: code -> its general meaning (a tool may say more about its case)
EXIT_STATUSES = {
    EXIT_OK: "success",
    EXIT_FAILED: "failed: the run did not achieve what was asked (the message says why)",
    EXIT_BAD_INPUT: USAGE_TEXT,
    EXIT_PARTIAL: "partial: some of the work done and written, not all",
    EXIT_TIMEOUT: "a wall-clock limit passed",
    EXIT_INTERRUPTED: "interrupted (SIGINT or SIGTERM); children stopped",
}


def exit_codes(*entries) -> Tuple[Tuple[int, str], ...]:
    """The ``(code, meaning)`` list of a tool's --help: each entry a code of
    :data:`EXIT_STATUSES` (its general meaning) or ``(code, the tool's own words)``.
    A code outside the table is a bug (AssertionError)."""
    out = []
    for e in entries:
        code, text = e if isinstance(e, tuple) else (e, EXIT_STATUSES.get(e, ""))
        assert code in EXIT_STATUSES, "exit status %r is not in dhrta.util.cli.EXIT_STATUSES" % (code,)
        out.append((code, text))
    return tuple(out)


def interrupt_exits() -> None:
    """SIGTERM exits like SIGINT (:data:`EXIT_INTERRUPTED`, through ``SystemExit``, so
    atexit handlers and ``finally`` blocks run).  Call from the main thread."""
    import signal

    def on_term(signum, frame):
        raise SystemExit(EXIT_INTERRUPTED)
    signal.signal(signal.SIGTERM, on_term)


def run_main(main, argv: Optional[Sequence[str]] = None, fast_exit: bool = False) -> None:
    """``sys.exit(main(argv))`` for a script: SIGTERM and Ctrl-C (KeyboardInterrupt) end
    it with :data:`EXIT_INTERRUPTED` (a tool may install its own handlers in ``main``),
    with a one-line message instead of a traceback.

    ``fast_exit``: after the exit handlers have run and the output is flushed, the
    process ends without tearing the interpreter down (for a tool that leaves many
    objects behind: collecting them took 0.3-0.5 s of a 2 s planning run at load 20)."""
    import threading
    if threading.current_thread() is threading.main_thread():
        interrupt_exits()
    try:
        code = main(argv) if argv is not None else main()
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        code = EXIT_INTERRUPTED
    except SystemExit as exc:  # --help, bad usage, a signal handler
        if not fast_exit:
            raise
        code = exc.code
    if not fast_exit:
        sys.exit(code)
    code = code if isinstance(code, int) else (0 if code is None else 1)  # as sys.exit reads it
    import atexit
    atexit._run_exitfuncs()
    for f in (sys.stdout, sys.stderr):
        try:
            f.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


TIMEOUT_MEANING = ("planning budget: wall-clock seconds for planning one whole problem, every robot of it "
                   "(the same meaning in every dhrta tool)")
RUN_TIMEOUT_MEANING = "wall-clock limit of one whole mission run, s (start to report)"
JSON_MEANING = "print the summary as one JSON object, the last line of stdout"


def version() -> str:
    """The version in dhrta's package.xml (found like every other file), or "unknown"."""
    try:
        return ET.parse(os.path.join(paths.package_path("dhrta"), "package.xml")).findtext("version") or "unknown"
    except (paths.PackageNotFound, OSError, ET.ParseError):
        return "unknown"


class _VersionAction(argparse.Action):
    """``--version`` that looks the version up only when it is asked for: finding
    package.xml loads rospkg (30 ms), which no other run of a tool needs."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="show program's version number and exit"):
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        parser._print_message("%s %s\n" % (parser.prog, version()), sys.stdout)
        parser.exit()


def add_version(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``--version``: print ``PROG VERSION`` and exit 0."""
    parser.add_argument("--version", action=_VersionAction)
    return parser


def exit_status(codes: Sequence[Tuple[int, str]]) -> str:
    """The ``exit status:`` section of a --help epilog, one ``N  meaning`` line per code."""
    lines = ["exit status:"]
    for code, text in codes:
        first, *rest = text.split("\n")
        lines.append("  %-3d %s" % (code, first))
        lines.extend("      " + r for r in rest)
    return "\n".join(lines) + "\n"


def make_parser(prog: str, description: str, codes: Sequence[Tuple[int, str]], epilog: str = "",
                json_help: Optional[str] = None) -> argparse.ArgumentParser:
    """A parser with the shared parts: ``--version``, ``--json`` (when ``json_help`` is
    given), and an epilog ending in the exit statuses (text kept as written)."""
    parts = [epilog.rstrip("\n") + "\n"] if epilog.strip() else []
    parts.append(exit_status(codes))
    p = argparse.ArgumentParser(prog=prog, description=description, epilog="\n".join(parts),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    add_version(p)
    if json_help is not None:
        p.add_argument("--json", action="store_true", help=json_help or JSON_MEANING)
    return p


def add_timeout(parser, default: Optional[float], detail: str = "") -> None:
    """``--timeout S`` with the one meaning (:data:`TIMEOUT_MEANING`)."""
    text = TIMEOUT_MEANING + (("; " + detail) if detail else "")
    if default is not None:
        text += " (default %g)" % default
    parser.add_argument("--timeout", type=float, default=default, metavar="S", help=text)


def add_run_timeout(parser, default: float, detail: str = "") -> None:
    """``--run-timeout S``: the wall-clock limit of a whole mission run."""
    parser.add_argument("--run-timeout", type=float, default=default, metavar="S",
                        help=RUN_TIMEOUT_MEANING + (("; " + detail) if detail else "") + " (default %g)" % default)


def add_out(parser, required: bool = True, contents: str = "", default_text: str = "") -> None:
    """``--out DIR``: the tool's output folder (created)."""
    text = "output folder (created)" + ((": " + contents) if contents else "")
    if default_text:
        text += " (default %s)" % default_text
    parser.add_argument("--out", required=required, default=None if required else "", metavar="DIR", help=text)


def deprecated(parser, old: str, new: str, dest: str, **kwargs) -> None:
    """An old spelling ``old`` kept working: stores into ``dest`` like ``new`` and says
    on stderr that it is deprecated.  Not shown in --help."""
    prog = parser.prog

    class Deprecated(argparse.Action):
        def __call__(self, p, namespace, values, option_string=None):
            sys.stderr.write("%s: %s is deprecated, use %s\n" % (prog, option_string, new))
            setattr(namespace, self.dest, values)

    parser.add_argument(old, dest=dest, action=Deprecated, help=argparse.SUPPRESS, **kwargs)


def warn_deprecated(prog: str, what: str, instead: str, stream=None) -> None:
    """The deprecation message of an old usage a tool still accepts."""
    (stream or sys.stderr).write("%s: %s is deprecated, %s\n" % (prog, what, instead))


def ros_free(argv: Optional[Sequence[str]]) -> list:
    """``argv`` (default ``sys.argv[1:]``) without roslaunch's ``__name:=``-style remappings."""
    return [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("__")]


def parse(parser: argparse.ArgumentParser, argv: Optional[Sequence[str]] = None) -> argparse.Namespace:
    """Parse ``argv`` (default ``sys.argv[1:]``), ignoring roslaunch's remappings."""
    return parser.parse_args(ros_free(argv))


NODE_EXIT_CODES = exit_codes((EXIT_OK, "shut down (the launch ended, SIGINT)"),
                              (EXIT_BAD_INPUT, "bad parameters or input files (the message names the parameter "
                                               "or file)"))


def node_cli(prog: str, description: str, argv: Optional[Sequence[str]] = None,
             codes: Sequence[Tuple[int, str]] = NODE_EXIT_CODES, stdout=None) -> None:
    """The command line of a ROS node: ``-h``/``--help`` and ``--version`` answer (and exit)
    before the node looks for a master; everything else (``__name:=``, ``_param:=value``,
    remappings) is left to rospy."""
    args = sys.argv[1:] if argv is None else list(argv)
    out = stdout or sys.stdout
    if "-h" in args or "--help" in args:
        out.write("usage: rosrun dhrta %s [-h] [--version] [__name:=NAME] [_PARAM:=VALUE ...] [FROM:=TO ...]\n\n"
                  "%s\n\nIts parameters (~name) are read once at start; see the launch files in\n"
                  "$(rospack find dhrta_bringup).\n\n%s" % (prog, description, exit_status(codes)))
        raise SystemExit(EXIT_OK)
    if "--version" in args:
        out.write("%s %s\n" % (prog, version()))
        raise SystemExit(EXIT_OK)
