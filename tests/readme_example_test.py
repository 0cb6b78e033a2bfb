#!/usr/bin/env python3
"""The README's curl worked example, run against a real handeyed (issue 12).

Takes the ```sh blocks of the README section "Worked example: the daemon with curl", points `B` at
a daemon started here on a free port with a fresh database, runs the blocks in one bash (from the
repository root, as the README says), and compares the output of every command that the README
follows with a `#   ` comment with that comment: the same JSON, strings equal, numbers within
NUMBER_TOLERANCE (absolute; the README rounds X to 4 decimals, the figures to 2). A "..." in the
README's string or list stands for "anything from here on". Session ids differ from run to run
and are not shown in the README.

Usage: readme_example_test.py HANDEYED_BINARY REPOSITORY_ROOT
Exit 77 (skipped) when curl or jq is missing.
"""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

NUMBER_TOLERANCE = 5e-3
SECTION = "## Worked example: the daemon with curl"
MARKER = "@@readme-example-end-of-command@@"


def blocks(readme):
    section = readme.split(SECTION, 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```sh\n(.*?)```", section, re.S)


def segments(block):
    """[(command lines, expected output or None)]: a command runs until its `#   ` comment."""
    out, command, expected = [], [], []
    for line in block.splitlines():
        if line.startswith("#   ") or (expected and line.startswith("#    ")):
            expected.append(line[1:].strip())
            continue
        if expected:
            out.append((command, " ".join(expected)))
            command, expected = [], []
        command.append(line)
    if command or expected:
        out.append((command, " ".join(expected) if expected else None))
    return out


def matches(expected, actual, where):
    """Problems (strings) comparing the README's JSON with the output's."""
    if isinstance(expected, bool) or expected is None:
        return [] if expected == actual else [f"{where}: README {expected!r}, got {actual!r}"]
    if isinstance(expected, (int, float)):
        ok = isinstance(actual, (int, float)) and not isinstance(actual, bool) and \
            abs(expected - actual) <= NUMBER_TOLERANCE
        return [] if ok else [f"{where}: README {expected!r}, got {actual!r}"]
    if isinstance(expected, str):
        if expected.endswith("..."):
            ok = isinstance(actual, str) and actual.startswith(expected[:-3])
        else:
            ok = expected == actual
        return [] if ok else [f"{where}: README {expected!r}, got {actual!r}"]
    if isinstance(expected, list):
        if not isinstance(actual, list):
            return [f"{where}: README a list, got {actual!r}"]
        open_ended = bool(expected) and expected[-1] == "..."
        items = expected[:-1] if open_ended else expected
        if len(actual) < len(items) or (not open_ended and len(actual) != len(items)):
            return [f"{where}: README {len(items)} items, got {len(actual)}"]
        problems = []
        for k, item in enumerate(items):
            problems += matches(item, actual[k], f"{where}[{k}]")
        return problems
    if isinstance(expected, dict):
        if not isinstance(actual, dict):
            return [f"{where}: README an object, got {actual!r}"]
        problems = []
        for key, value in expected.items():
            if key not in actual:
                problems.append(f"{where}.{key}: missing")
            else:
                problems += matches(value, actual[key], f"{where}.{key}")
        return problems
    return [f"{where}: cannot compare {expected!r}"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    daemon, root = sys.argv[1], sys.argv[2]
    for tool in ("curl", "jq", "bash"):
        if shutil.which(tool) is None:
            print(f"skipped: {tool} is not installed")
            return 77
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    parts = [segment for block in blocks(readme) for segment in segments(block)]
    checked = [p for p in parts if p[1] is not None]
    if len(checked) < 5:
        print(f"FAIL: expected at least 5 commands with shown output, found {len(checked)}")
        return 1

    port = free_port()
    with tempfile.TemporaryDirectory() as tmp:
        log = open(os.path.join(tmp, "handeyed.log"), "w", encoding="utf-8")
        process = subprocess.Popen([daemon, "--listen", f"127.0.0.1:{port}", "--db",
                                    os.path.join(tmp, "handeye.db"), "--durability", "normal"],
                                   stdout=log, stderr=subprocess.STDOUT)
        try:
            base = f"http://127.0.0.1:{port}"
            for _ in range(200):
                try:
                    urllib.request.urlopen(base + "/healthz", timeout=1)
                    break
                except OSError:
                    time.sleep(0.05)
            script = ["set -o pipefail"]
            for command, expected in parts:
                lines = [re.sub(r"^B=http://127\.0\.0\.1:8080$", f"B={base}", l) for l in command]
                script += lines
                if expected is not None:
                    script.append(f"printf '\\n{MARKER}\\n'")
            done = subprocess.run(["bash", "-c", "\n".join(script)], cwd=root, capture_output=True,
                                  text=True, timeout=120, check=False)
        finally:
            process.terminate()
            process.wait(timeout=30)
            log.close()
    outputs = done.stdout.split(f"\n{MARKER}\n")
    problems = []
    if done.returncode != 0:
        problems.append(f"the example exited {done.returncode}: {done.stderr}")
    for k, (command, expected) in enumerate(checked):
        shown = command[-1] if command else "?"
        actual_text = outputs[k].strip() if k < len(outputs) else ""
        try:
            actual = json.loads(actual_text)
        except json.JSONDecodeError:
            problems.append(f"command {k + 1} ({shown}): output is not JSON: {actual_text!r}")
            continue
        try:
            wanted = json.loads(expected.replace(", ...]", ', "..."]'))
        except json.JSONDecodeError as e:
            problems.append(f"command {k + 1}: the README's output is not JSON ({e}): {expected}")
            continue
        found = matches(wanted, actual, f"command {k + 1}")
        problems += found
        print(f"{'ok  ' if not found else 'FAIL'} command {k + 1}: {shown.strip()[:70]}")
    for p in problems:
        print("FAIL:", p)
    if problems:
        print(done.stderr)
        return 1
    print(f"README example: {len(checked)} outputs match (numbers within {NUMBER_TOLERANCE})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
