#!/usr/bin/env python3
"""Which C++ sources clang-tidy must check again since a baseline commit at which the whole tree
was clean (deploy/check-tidy.sh --since-baseline, .ci/tidy-baseline).

Prints the .cc files that changed since the baseline or include, directly or through other
project headers, a header that changed; prints ALL when the whole tree must be checked: the
baseline is not in this clone (a shallow clone, a rewritten history), or what every file's
findings depend on changed (.clang-tidy, the top-level CMake file and its flags, the tidy scripts).
"""
import os
import re
import subprocess
import sys

# A change to any of these can change the findings of every file.
# (The top-level CMakeLists.txt sets the warning flags; the others list sources, and a new source
# is a changed file of its own.)
EVERYTHING = re.compile(
    r"^(CMakeLists\.txt|\.clang-tidy|deploy/(check-tidy\.sh|tidy_scope\.py))$")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)


def git(*args):
    return subprocess.run(["git", *args], check=True, capture_output=True, text=True).stdout


def project_includes(path, tracked):
    """The project files `path` includes: "solver/x.h" from the root, else beside the file."""
    with open(path, encoding="utf-8", errors="replace") as source:
        text = source.read()
    found = set()
    for name in INCLUDE.findall(text):
        for candidate in (name, os.path.normpath(os.path.join(os.path.dirname(path), name))):
            if candidate in tracked:
                found.add(candidate)
                break
    return found


def affected_sources(changed, tracked):
    includes = {path: project_includes(path, tracked) for path in tracked}
    closure = {}

    def reach(path, visiting=frozenset()):
        if path not in closure:
            seen = set()
            for header in includes.get(path, ()):
                if header not in visiting:
                    seen.add(header)
                    seen |= reach(header, visiting | {path})
            closure[path] = seen
        return closure[path]

    return sorted(path for path in tracked
                  if path.endswith(".cc") and (path in changed or reach(path) & changed))


def main():
    baseline = sys.argv[1]
    if subprocess.run(["git", "cat-file", "-e", baseline + "^{commit}"],
                      capture_output=True).returncode != 0:
        print("ALL")
        return
    # Against the working tree: committed and uncommitted changes alike.
    changed = set(git("diff", "--name-only", baseline).split())
    if any(EVERYTHING.search(path) for path in changed):
        print("ALL")
        return
    tracked = {path for path in git("ls-files", "*.cc", "*.h").split() if os.path.exists(path)}
    for path in affected_sources(changed, tracked):
        print(path)


if __name__ == "__main__":
    main()
