#!/usr/bin/env python3
"""Sum up every JUnit XML result file under a directory (gtest, rostest, pytest).

Prints each failing test case with the last lines of its failure message (so that
the tail of a CI log says why), then, as the very last line,
``N passed, N failed[, N skipped]``.  Exits 1 when anything failed or when no
test ran at all (an empty run is a broken run, not a green one).
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


WHY_LINES = 6


def why(element):
    """The last lines of a failure's message and text, indented."""
    text = "\n".join(t for t in (element.get("message", ""), element.text or "") if t.strip())
    lines = [ln for ln in text.splitlines() if ln.strip()][-WHY_LINES:]
    return "".join("\n    " + ln[:300] for ln in lines)


def summarize(root):
    passed, failed, skipped, failures = 0, 0, 0, []
    for path in sorted(pathlib.Path(root).rglob("*.xml")):
        try:
            tree = ET.parse(path)
        except ET.ParseError as exc:
            failed += 1
            failures.append(f"{path}: unreadable result file ({exc})")
            continue
        for case in tree.iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            bad = case.find("failure")
            if bad is None:
                bad = case.find("error")
            if bad is not None:
                failed += 1
                failures.append(f"{path.name}: {name}" + why(bad))
            elif case.find("skipped") is not None:
                skipped += 1
            else:
                passed += 1
    return passed, failed, skipped, failures


def main(argv):
    root = argv[1] if len(argv) > 1 else "build/test_results"
    passed, failed, skipped, failures = summarize(root)
    for line in failures:
        print(f"FAILED {line}")
    if passed + failed == 0:
        print(f"no test results under {root}")
        failed = 1
    tail = f", {skipped} skipped" if skipped else ""
    print(f"{passed} passed, {failed} failed{tail}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
