#!/usr/bin/env python3
"""A controller feeding one session one pair at a time (issue 18, item 3).

Starts handeyed on a free loopback port with a temporary database, creates a session with
auto-solve on and one with it off, posts the same N simulated stops (bench/scale_dataset, the
realistic cell) into each, one durable single-pair POST after another on one keep-alive
connection, and prints for each: the ingest time (first POST to last 201) and, with auto-solve on,
the lag from the last 201 until the served calibration covers all N pairs, the number of
background solves and whether the last was warm-started (diagnostics.warm_start). The ratio of
the two ingest times is the cost of background solving to the feeding controller.

    bench/feed_bench.py                       # 2000 stops, build/ (Release)
    STOPS=500 BUILD_DIR=build bench/feed_bench.py

Environment: BUILD_DIR (default build/), STOPS (2000), CONFIGURATION (eye_in_hand), SEED (7),
DAEMON_ARGS (more handeyed flags), ORDER ("off on": which session is fed first).
Exit status 0 whatever the figures: this is a measurement, the targets are printed beside them.
"""

import http.client
import json
import os
import shlex
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"))
STOPS = int(os.environ.get("STOPS", "2000"))
CONFIGURATION = os.environ.get("CONFIGURATION", "eye_in_hand")
SEED = os.environ.get("SEED", "7")
COVERAGE_DEADLINE_S = 60.0


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(conn, method, path, body=None):
    headers = {"Content-Type": "application/json"} if body is not None else {}
    conn.request(method, path, body=body, headers=headers)
    response = conn.getresponse()
    data = response.read()
    return response.status, data


def wait_ready(port, daemon):
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if daemon.poll() is not None:
            sys.exit(f"feed_bench: handeyed exited with {daemon.returncode}")
        try:
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=2)
            status, _ = request(conn, "GET", "/readyz")
            conn.close()
            if status == 200:
                return
        except OSError:
            pass
        time.sleep(0.05)
    sys.exit("feed_bench: handeyed not ready within 30 s")


def feed(port, pairs, auto_solve):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    session = {"name": f"feed auto_solve={auto_solve}", "configuration": CONFIGURATION,
               "auto_solve": {"enabled": auto_solve}}
    status, data = request(conn, "POST", "/v1/sessions", json.dumps(session))
    if status != 201:
        sys.exit(f"feed_bench: session create answered {status}: {data[:200]!r}")
    sid = json.loads(data)["id"]
    bodies = [json.dumps(pair) for pair in pairs]
    start = time.monotonic()
    for i, body in enumerate(bodies):
        status, data = request(conn, "POST", f"/v1/sessions/{sid}/poses", body)
        if status != 201:
            sys.exit(f"feed_bench: pair {i} answered {status}: {data[:200]!r}")
    ingest = time.monotonic() - start
    lag, solves = None, None
    if auto_solve:
        last = time.monotonic()
        while time.monotonic() - last < COVERAGE_DEADLINE_S:
            status, data = request(conn, "GET", f"/v1/sessions/{sid}/calibration")
            document = json.loads(data) if status == 200 else {}
            if document.get("pose_count") == len(pairs):
                lag = time.monotonic() - last
                # How many background solves ran, and whether the last started from the one before.
                _, session_data = request(conn, "GET", f"/v1/sessions/{sid}")
                solves = (json.loads(session_data).get("solve_count"),
                          document.get("diagnostics", {}).get("warm_start"))
                break
            time.sleep(0.02)
    conn.close()
    return ingest, lag, solves


def main():
    handeyed = os.path.join(BUILD, "server", "handeyed")
    generator = os.path.join(BUILD, "bench", "scale_dataset")
    for binary in (handeyed, generator):
        if not os.access(binary, os.X_OK):
            sys.exit(f"feed_bench: missing {binary}: build the handeyed and scale_dataset targets")
    dataset = json.loads(subprocess.run([generator, str(STOPS), CONFIGURATION, SEED],
                                        check=True, capture_output=True, text=True).stdout)
    pairs = dataset["pairs"]
    with tempfile.TemporaryDirectory(prefix="handeye-feed-bench.") as tmp:
        port = free_port()
        args = [handeyed, "--listen", f"127.0.0.1:{port}", "--db", os.path.join(tmp, "feed.db")]
        args += shlex.split(os.environ.get("DAEMON_ARGS", ""))
        daemon = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_ready(port, daemon)
            results = {}
            for mode in os.environ.get("ORDER", "off on").split():
                results[mode] = feed(port, pairs, auto_solve=(mode == "on"))
        finally:
            daemon.terminate()
            daemon.wait(timeout=30)
    off, _, _ = results["off"]
    on, lag, solves = results["on"]
    print(f"stops: {STOPS} ({CONFIGURATION}), one durable single-pair POST at a time")
    print(f"ingest, auto-solve off: {off:.2f} s ({STOPS / off:.0f} pairs/s)")
    print(f"ingest, auto-solve on:  {on:.2f} s ({STOPS / on:.0f} pairs/s)")
    print(f"ratio on/off: {on / off:.2f} (target <= 1.5)")
    if lag is None:
        print(f"calibration of all {STOPS} pairs: not within {COVERAGE_DEADLINE_S:.0f} s (target 5 s)")
    else:
        print(f"calibration of all {STOPS} pairs: {lag:.2f} s after the last 201 (target <= 5 s)")
        print(f"background solves: {solves[0]}; the last one warm-started: {solves[1]}")


if __name__ == "__main__":
    main()
