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
    return why_text("\n".join(t for t in (element.get("message", ""), element.text or "") if t.strip()))


def why_text(text):
    lines = [ln for ln in text.splitlines() if ln.strip() and ln.strip() not in ("<![CDATA[", "]]>")][-WHY_LINES:]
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
        root_el = tree.getroot()
        suites = [root_el] if root_el.tag == "testsuite" else list(root_el.iter("testsuite"))
        for suite in suites:
            bad_cases = 0
            for case in suite.findall("testcase"):
                name = f"{case.get('classname', '')}.{case.get('name', '')}"
                bad = case.find("failure")
                if bad is None:
                    bad = case.find("error")
                if bad is not None:
                    failed += 1
                    bad_cases += 1
                    failures.append(f"{path.name}: {name}" + why(bad))
                elif case.find("skipped") is not None:
                    skipped += 1
                else:
                    passed += 1
            # errors the suite counts outside its test cases: the test never ran (a
            # rostest whose check node or a node it needs died), which must not pass
            outside = _count(suite, "errors") + _count(suite, "failures") - bad_cases
            if outside > 0:
                failed += outside
                failures.append(f"{path.name}: suite {suite.get('name', '?')}: {outside} error(s) outside any "
                                f"test case (the test did not run)" + why_text(suite.findtext("system-err") or ""))
    return passed, failed, skipped, failures


def _count(element, attr):
    try:
        return int(element.get(attr, "0") or 0)
    except ValueError:
        return 0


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
