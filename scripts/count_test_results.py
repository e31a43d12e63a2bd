#!/usr/bin/env python3
"""Counts test cases in the JUnit XML files under a directory: one line per file, then
"N passed, N failed[, N skipped]". Exit 1 when any failed or none ran. (catkin_test_results
counts gtest 1.12 files twice, once per <testsuites> and once per <testsuite>.)"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main(root):
    passed = failed = skipped = 0
    for path in sorted(pathlib.Path(root).rglob("*.xml")):
        try:
            cases = ET.parse(path).getroot().iter("testcase")
        except ET.ParseError as err:
            print("%s: unreadable (%s)" % (path.name, err))
            failed += 1
            continue
        p = f = s = 0
        for case in cases:
            if case.find("failure") is not None or case.find("error") is not None:
                f += 1
                print("FAILED: %s.%s" % (case.get("classname"), case.get("name")))
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                s += 1
            else:
                p += 1
        if p + f + s == 0:
            print("%s: no test cases (the test did not run)" % path.name)
            f += 1
        print("%s: %d passed, %d failed" % (path.relative_to(root), p, f))
        passed, failed, skipped = passed + p, failed + f, skipped + s
    line = "%d passed, %d failed" % (passed, failed)
    if skipped:
        line += ", %d skipped" % skipped
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
