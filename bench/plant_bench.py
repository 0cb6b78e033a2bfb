#!/usr/bin/env python3
"""handeyed at plant scale (issue 18, item 6).

Starts handeyed on a free loopback port with a temporary SQLite database and measures:
1. Many sessions: SESSIONS sessions (10,000) of PAIRS pairs (20) each, created by CLIENTS (8)
   clients, each session one POST of the session and one POST of its 20 pairs (a simulated
   realistic cell, bench/scale_dataset), auto-solve on. Figures: creation time, the drain (from
   the last 201 until every session is solved: the background solves catching up), the daemon's
   RSS, the database's size per pair (and each table's: SQLite's dbstat), the first page of the
   session list (median of 20 GETs), and a restart: time from exec to /readyz 200 on the filled
   database.
2. Streaming: STREAMS sessions (100) fed single pairs at once, one client each, STREAM_PAIRS (50)
   pairs per session back to back. Figures: pairs/s, POST latency p50/p99, and the lag from the
   last 201 until every session's calibration covers all its pairs.

    bench/plant_bench.py                             # full scale (several minutes)
    SESSIONS=1000 STREAMS=20 bench/plant_bench.py    # quick look

Environment: BUILD_DIR (build/), SESSIONS, PAIRS, CLIENTS, STREAMS, STREAM_PAIRS, DAEMON_ARGS
(more handeyed flags), ONLY ("sessions" or "streams"), WATCH (how the drain is watched, every
0.2 s: "metrics", the sessions gauge, or "list", every page of the session list). A measurement: exit status 0 whatever the
figures; the issue's targets are printed beside them.
"""

import concurrent.futures
import http.client
import json
import os
import shlex
import socket
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"))
SESSIONS = int(os.environ.get("SESSIONS", "10000"))
PAIRS = int(os.environ.get("PAIRS", "20"))
CLIENTS = int(os.environ.get("CLIENTS", "8"))
STREAMS = int(os.environ.get("STREAMS", "100"))
STREAM_PAIRS = int(os.environ.get("STREAM_PAIRS", "50"))
ONLY = os.environ.get("ONLY", "")
WATCH = os.environ.get("WATCH", "metrics")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client:
    """One keep-alive connection."""

    def __init__(self, port):
        self.conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)

    def call(self, method, path, body=None):
        headers = {"Content-Type": "application/json"} if body is not None else {}
        self.conn.request(method, path, body=body, headers=headers)
        response = self.conn.getresponse()
        return response.status, response.read()

    def close(self):
        self.conn.close()


class Daemon:
    def __init__(self, db):
        self.db = db
        self.port = free_port()
        self.process = None

    def start(self):
        args = [os.path.join(BUILD, "server", "handeyed"), "--listen", f"127.0.0.1:{self.port}",
                "--db", self.db] + shlex.split(os.environ.get("DAEMON_ARGS", ""))
        started = time.monotonic()
        self.process = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while time.monotonic() - started < 120:
            if self.process.poll() is not None:
                sys.exit(f"plant_bench: handeyed exited with {self.process.returncode}")
            try:
                client = Client(self.port)
                status, _ = client.call("GET", "/readyz")
                client.close()
                if status == 200:
                    return time.monotonic() - started
            except OSError:
                pass
            time.sleep(0.01)
        sys.exit("plant_bench: handeyed not ready within 120 s")

    def rss_mb(self):
        with open(f"/proc/{self.process.pid}/status") as status:
            for line in status:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
        return float("nan")

    def stop(self):
        self.process.terminate()
        self.process.wait(timeout=60)


def simulated_pairs(stops, seed):
    generator = os.path.join(BUILD, "bench", "scale_dataset")
    text = subprocess.run([generator, str(stops), "eye_in_hand", str(seed)], check=True,
                          capture_output=True, text=True).stdout
    return json.loads(text)["pairs"]


def create_session(client, name):
    status, data = client.call("POST", "/v1/sessions", json.dumps({"name": name, "configuration": "eye_in_hand"}))
    if status != 201:
        sys.exit(f"plant_bench: session create answered {status}: {data[:200]!r}")
    return json.loads(data)["id"]


def unsolved_count(client):
    """Sessions still waiting for their solve (collecting, ready or solving). WATCH=metrics (the
    default): the daemon's handeye_sessions gauge on /metrics, counted from the session rows
    alone. WATCH=list: every page of the session list, as a dashboard listing the whole plant
    would; each page answers full session documents, so the daemon computes the status of every
    session whose revision changed (and of every one its status cache dropped)."""
    if WATCH == "list":
        return unsolved_in_list(client)
    status, data = client.call("GET", "/metrics")
    if status != 200:
        sys.exit(f"plant_bench: /metrics answered {status}: {data[:200]!r}")
    waiting, seen = 0, False
    for line in data.decode().splitlines():
        if line.startswith('handeye_sessions{state="'):
            seen = True
            state = line.split('"')[1]
            if state in ("collecting", "ready", "solving"):
                waiting += int(float(line.rsplit(" ", 1)[1]))
    if not seen:
        sys.exit("plant_bench: /metrics has no handeye_sessions gauge")
    return waiting


def unsolved_in_list(client):
    waiting, cursor = 0, None
    while True:
        path = "/v1/sessions?limit=1000" + (f"&cursor={cursor}" if cursor else "")
        status, data = client.call("GET", path)
        if status != 200:
            sys.exit(f"plant_bench: the session list answered {status}: {data[:200]!r}")
        page = json.loads(data)
        waiting += sum(1 for s in page["sessions"] if s["state"] in ("collecting", "ready", "solving"))
        cursor = page.get("next_cursor")
        if not cursor:
            return waiting


def bytes_by_table(db):
    """Pages in use per table, its indexes counted with it (SQLite's dbstat), largest first."""
    connection = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return connection.execute(
            "SELECT COALESCE(m.tbl_name, s.name), SUM(s.pgsize) FROM dbstat AS s"
            " LEFT JOIN sqlite_master AS m ON m.name = s.name GROUP BY 1 ORDER BY 2 DESC").fetchall()
    finally:
        connection.close()


def many_sessions(daemon, db):
    body = json.dumps({"pairs": simulated_pairs(PAIRS, 11)})
    ids = []
    lock = threading.Lock()

    def work(first):
        client = Client(daemon.port)
        for k in range(first, SESSIONS, CLIENTS):
            sid = create_session(client, f"plant {k}")
            status, data = client.call("POST", f"/v1/sessions/{sid}/poses", body)
            if status != 201:
                sys.exit(f"plant_bench: pairs answered {status}: {data[:200]!r}")
            with lock:
                ids.append(sid)
        client.close()

    started = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(CLIENTS) as pool:
        list(pool.map(work, range(CLIENTS)))
    created = time.monotonic() - started
    client = Client(daemon.port)
    drain_start = time.monotonic()
    while unsolved_count(client) > 0 and time.monotonic() - drain_start < 1800:
        time.sleep(0.2)
    drain = time.monotonic() - drain_start
    rss = daemon.rss_mb()
    page_ms = []
    for _ in range(20):
        t = time.monotonic()
        status, _ = client.call("GET", "/v1/sessions?limit=50")
        page_ms.append((time.monotonic() - t) * 1000)
    client.close()
    daemon.stop()
    size = sum(os.path.getsize(p) for p in (db, db + "-wal") if os.path.exists(p))
    tables = bytes_by_table(db)
    restart = daemon.start()
    watched = "the sessions gauge" if WATCH != "list" else "every page of the session list"
    print(f"{SESSIONS} sessions x {PAIRS} pairs, {CLIENTS} clients, auto-solve on, drain watched on "
          f"{watched}:")
    print(f"  created in {created:.1f} s ({SESSIONS / created:.0f} sessions/s)")
    print(f"  background solves drained {drain:.1f} s after the last 201 (target <= 60 s)")
    print(f"  daemon RSS after the drain: {rss:.0f} MB")
    print(f"  database: {size / 1e6:.1f} MB, {size / (SESSIONS * PAIRS):.0f} bytes per pair"
          f" (target <= 500 + a small document per solve)")
    for table, table_bytes in tables:
        print(f"    {table}: {table_bytes / 1e6:.1f} MB,"
              f" {table_bytes / (SESSIONS * PAIRS):.0f} bytes per pair")
    print(f"  first page of the session list (50): median {statistics.median(page_ms):.1f} ms")
    print(f"  restart to /readyz on this database: {restart:.2f} s")


def streaming(daemon):
    pairs = simulated_pairs(STREAM_PAIRS, 12)
    bodies = [json.dumps(pair) for pair in pairs]
    setup = Client(daemon.port)
    ids = [create_session(setup, f"stream {k}") for k in range(STREAMS)]
    setup.close()
    latencies = []
    lock = threading.Lock()
    barrier = threading.Barrier(STREAMS)

    def feed(sid):
        client = Client(daemon.port)
        mine = []
        barrier.wait()
        for body in bodies:
            t = time.monotonic()
            status, data = client.call("POST", f"/v1/sessions/{sid}/poses", body)
            mine.append(time.monotonic() - t)
            if status != 201:
                sys.exit(f"plant_bench: pair answered {status}: {data[:200]!r}")
        client.close()
        with lock:
            latencies.extend(mine)
        return time.monotonic()

    started = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(STREAMS) as pool:
        ends = list(pool.map(feed, ids))
    last = max(ends)
    elapsed = last - started
    client = Client(daemon.port)
    pending = set(ids)
    while pending and time.monotonic() - last < 600:
        for sid in list(pending):
            status, data = client.call("GET", f"/v1/sessions/{sid}/calibration")
            if status == 200 and json.loads(data).get("pose_count") == STREAM_PAIRS:
                pending.discard(sid)
        time.sleep(0.05)
    lag = time.monotonic() - last
    client.close()
    latencies.sort()
    count = len(latencies)
    print(f"{STREAMS} sessions streaming single pairs at once ({STREAM_PAIRS} each), auto-solve on:")
    print(f"  {count / elapsed:.0f} pairs/s; POST latency p50 {latencies[count // 2] * 1000:.1f} ms,"
          f" p99 {latencies[int(count * 0.99)] * 1000:.1f} ms")
    if pending:
        print(f"  {len(pending)} sessions not covering all their pairs 600 s after the last 201")
    else:
        print(f"  every calibration covered all its pairs {lag:.1f} s after the last 201")


def main():
    for binary in ("server/handeyed", "bench/scale_dataset"):
        if not os.access(os.path.join(BUILD, binary), os.X_OK):
            sys.exit(f"plant_bench: missing {BUILD}/{binary}: build handeyed and scale_dataset")
    with tempfile.TemporaryDirectory(prefix="handeye-plant-bench.") as tmp:
        if ONLY in ("", "sessions"):
            db = os.path.join(tmp, "plant.db")
            daemon = Daemon(db)
            daemon.start()
            try:
                many_sessions(daemon, db)
            finally:
                daemon.stop()
        if ONLY in ("", "streams"):
            daemon = Daemon(os.path.join(tmp, "streams.db"))
            daemon.start()
            try:
                streaming(daemon)
            finally:
                daemon.stop()


if __name__ == "__main__":
    main()
