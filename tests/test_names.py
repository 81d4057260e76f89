#!/usr/bin/env python3
"""The test-name check: no Catch2 TEST_CASE name under ROOT/tests holds a ';' or begins with '-'. CMake's
catch_discover_tests splits a name at ';' into pieces that match no test, and the test binary reads a name that begins
with '-' (such as "--help ...") as its own option, prints its usage and exits 0: either way ctest counts as passed a
test that never runs. Each offending TEST_CASE is printed as FILE:LINE: NAME and the exit status is 1.

    tests/test_names.py ROOT         check the tests under ROOT (exit 1 on a problem)
    tests/test_names.py --self-test  check that the checker catches such a name (and only it) in a made-up tree
"""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tree_check  # noqa: E402

TEST_CASE = re.compile(r'TEST_CASE\(\s*"((?:[^"\\]|\\.)*)"')


def problems(root):
    found = []
    for folder, dirs, files in os.walk(os.path.join(root, "tests")):
        dirs[:] = sorted(d for d in dirs if d not in {"__pycache__", "corpus"})
        for name in sorted(f for f in files if f.endswith((".cpp", ".h"))):
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read()
            for m in TEST_CASE.finditer(text):
                if ";" in m.group(1) or m.group(1).startswith("-"):
                    line = text.count("\n", 0, m.start()) + 1
                    found.append(f"{os.path.relpath(path, root)}:{line}: {m.group(1)}")
    return found


def self_test():
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "tests", "core"))
        with open(os.path.join(root, "tests", "core", "test_a.cpp"), "w") as f:
            f.write('TEST_CASE("fine, with a comma", "[a]") {}\n\nTEST_CASE("split here; never run", "[a]") {}\n'
                    'TEST_CASE("a quoted \\"x;y\\" too", "[a]") {}\n// "not a test; at all"\n'
                    'TEST_CASE("--help is an option", "[a]") {}\nTEST_CASE("a --help inside is fine", "[a]") {}\n')
        got = problems(root)
    want = ["tests/core/test_a.cpp:3: split here; never run", 'tests/core/test_a.cpp:4: a quoted \\"x;y\\" too',
            "tests/core/test_a.cpp:6: --help is an option"]
    ok = got == want
    print("self-test", "passed" if ok else f"FAILED: {got}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(tree_check.run(__doc__, problems, self_test, "test names: {n} problem(s)"))
