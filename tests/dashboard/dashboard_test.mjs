// Browser test of the dashboard: a real handeyed (temporary database, free port) fed with the
// bundled ETH ASL run in steps, the page driven by Debian's chromium (headless, playwright-core).
//
//   node dashboard_test.mjs BUILD_DIR
//
// Checks: the session appears in the list; its state goes collecting -> solved as poses arrive;
// the X shown equals the API's X; the vendor formats computed by the page parse back (through the
// daemon's own pose parser) to X; excluding a stop re-solves (solve count grows, the stop shows
// excluded); "compare methods" fills the comparison; the page shows "disconnected" when the
// daemon stops and recovers when it is back; with tokens, 401 asks for a token and a read token
// gets a clear 403 on exclude; and the page never requests any host but the daemon.
// Screenshots go to BUILD_DIR/dashboard-screenshots/.

import { spawn } from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
const source = path.resolve(here, "../..");
const buildDir = path.resolve(process.argv[2] || path.join(source, "build"));
const daemonBin = path.join(buildDir, "server", "handeyed");
const shots = path.join(buildDir, "dashboard-screenshots");
const example = JSON.parse(
  fs.readFileSync(path.join(source, "examples", "ethz_sr300_eye_in_hand.json"), "utf8"),
);
const started = Date.now();

// A bad stop: stop 20's robot rotation turned by 8° about its flange z axis (as a controller that
// reported a stale pose would), so that the daemon flags it as an outlier.
const BAD = 20;
{
  const M = example.pairs[BAD].robot.matrix;
  const a = (8 * Math.PI) / 180;
  const Rz = [
    [Math.cos(a), -Math.sin(a), 0],
    [Math.sin(a), Math.cos(a), 0],
    [0, 0, 1],
  ];
  const R = [0, 1, 2].map((r) =>
    [0, 1, 2].map((c) => M[r][0] * Rz[0][c] + M[r][1] * Rz[1][c] + M[r][2] * Rz[2][c]),
  );
  example.pairs[BAD].robot.matrix = [
    [...R[0], M[0][3]],
    [...R[1], M[1][3]],
    [...R[2], M[2][3]],
    [0, 0, 0, 1],
  ];
}

let failures = 0;
let passes = 0;
function check(ok, what) {
  if (ok) {
    passes++;
    console.log(`  ok   ${what}`);
  } else {
    failures++;
    console.log(`  FAIL ${what}`);
  }
}
const log = (m) => console.log(`[${((Date.now() - started) / 1000).toFixed(1)} s] ${m}`);

function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.listen(0, "127.0.0.1", () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
    srv.on("error", reject);
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ---------------------------------------------------------------- the daemon

class Daemon {
  constructor(port, dbPath, extraArgs = []) {
    this.base = `http://127.0.0.1:${port}`;
    this.args = [
      "--listen",
      `127.0.0.1:${port}`,
      "--db",
      dbPath,
      "--log-level",
      "warn",
      ...extraArgs,
    ];
    this.proc = null;
  }

  async start() {
    this.proc = spawn(daemonBin, this.args, { stdio: ["ignore", "inherit", "inherit"] });
    this.exited = new Promise((r) => this.proc.on("exit", r));
    let spawnError = null;
    this.proc.on("error", (e) => {
      spawnError = e;
    });
    for (let k = 0; k < 200; k++) {
      if (spawnError) throw new Error(`cannot start ${daemonBin}: ${spawnError.message}`);
      try {
        const res = await fetch(`${this.base}/healthz`);
        if (res.ok) return;
      } catch {
        // not up yet
      }
      await sleep(50);
    }
    throw new Error("handeyed did not start");
  }

  async stop() {
    if (!this.proc) return;
    this.proc.kill("SIGTERM");
    const timer = setTimeout(() => this.proc && this.proc.kill("SIGKILL"), 10000);
    await this.exited;
    clearTimeout(timer);
    this.proc = null;
  }

  async api(method, p, body, token) {
    const headers = {};
    if (body !== undefined) headers["Content-Type"] = "application/json";
    if (token) headers.Authorization = `Bearer ${token}`;
    const res = await fetch(`${this.base}${p}`, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
    });
    const text = await res.text();
    const json = text ? JSON.parse(text) : null;
    if (!res.ok) throw new Error(`${method} ${p}: ${res.status} ${text}`);
    return json;
  }
}

async function waitFor(what, fn, timeoutMs = 20000) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await sleep(150);
  }
  throw new Error(`timed out waiting for ${what} (last: ${last})`);
}

// ---------------------------------------------------------------- the test

// The ETH robot arm's raw streams (tests/data/ethz_raw; rows t, x, y, z, qx, qy, qz, qw): the robot's
// T_base_flange as given, the camera's T_target_cam inverted into T_cam_target.
function ethStream(file, invert) {
  const rows = fs
    .readFileSync(path.join(source, "tests/data/ethz_raw", file), "utf8")
    .trim()
    .split("\n");
  return rows.map((line) => {
    const [t, x, y, z, qx, qy, qz, qw] = line.split(",").map(Number);
    if (!invert)
      return { t, pose: { translation: [x, y, z], quaternion: { w: qw, x: qx, y: qy, z: qz } } };
    // inverse: q* and -R(q*) t
    const [w, a, b, c] = [qw, -qx, -qy, -qz];
    const rotate = ([vx, vy, vz]) => {
      const tx = 2 * (b * vz - c * vy),
        ty = 2 * (c * vx - a * vz),
        tz = 2 * (a * vy - b * vx);
      return [
        vx + w * tx + (b * tz - c * ty),
        vy + w * ty + (c * tx - a * tz),
        vz + w * tz + (a * ty - b * tx),
      ];
    };
    return { t, pose: { translation: rotate([-x, -y, -z]), quaternion: { w, x: a, y: b, z: c } } };
  });
}

async function main() {
  fs.mkdirSync(shots, { recursive: true });
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), "handeye-dashboard-"));
  const port = await freePort();
  const dbPath = path.join(tmp, "handeye.db");
  let daemon = new Daemon(port, dbPath);
  let context = null;
  try {
    await daemon.start();
    log(`handeyed on ${daemon.base}`);
    const session = await daemon.api("POST", "/v1/sessions", {
      name: "cell 7 wrist camera",
      configuration: "eye_in_hand",
      solver: { method: "idq", translation_norm: "l2", refine: true },
    });
    const id = session.id;

    // 0. The page and its files over plain HTTP: types, caching, 404 problems.
    for (const [file, type] of [
      ["/", "text/html"],
      ["/ui/app.js", "text/javascript"],
      ["/ui/style.css", "text/css"],
    ]) {
      const res = await fetch(`${daemon.base}${file}`);
      const tag = res.headers.get("etag");
      const again = await fetch(`${daemon.base}${file}`, { headers: { "If-None-Match": tag } });
      check(
        res.status === 200 &&
          res.headers.get("content-type").startsWith(type) &&
          res.headers.get("cache-control") === "no-cache" &&
          again.status === 304,
        `${file}: 200 ${type}, Cache-Control no-cache, 304 on its ETag`,
      );
    }
    const missing = await fetch(`${daemon.base}/ui/nope.js`);
    check(
      missing.status === 404 &&
        missing.headers.get("content-type").startsWith("application/problem+json"),
      "an unknown /ui/ file is a 404 problem",
    );

    context = await chromium.launchPersistentContext(path.join(tmp, "profile"), {
      executablePath: "/usr/bin/chromium",
      headless: true,
      args: [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
      ],
      viewport: { width: 1360, height: 900 },
      deviceScaleFactor: 1,
    });
    const page = context.pages()[0] || (await context.newPage());
    const requests = [];
    page.on("request", (r) => requests.push(r.url()));
    let notModified = 0;
    page.on("response", (r) => {
      if (r.status() === 304 && r.url().endsWith(`/v1/sessions/${id}`)) notModified++;
    });
    // Full-page screenshots from the top (else the sticky top bar is drawn at the scroll spot).
    const fullShot = async (name) => {
      await page.evaluate(() => window.scrollTo(0, 0));
      await page.screenshot({ path: path.join(shots, name), fullPage: true });
    };
    const consoleErrors = [];
    page.on("console", (m) => {
      if (m.type() === "error") consoleErrors.push(m.text());
    });
    page.on("pageerror", (e) => consoleErrors.push(String(e)));

    // 1. The list shows the session.
    await page.goto(`${daemon.base}/`);
    await page.waitForSelector(`#sessions-table tr[data-id="${id}"]`, { timeout: 10000 });
    check(true, "the session appears in the sessions list");
    check(
      (await page.textContent(`#sessions-table tr[data-id="${id}"]`)).includes(
        "cell 7 wrist camera",
      ),
      "the list shows the session's name",
    );
    const second = await daemon.api("POST", "/v1/sessions", {
      name: "cell 3 fixed camera",
      configuration: "eye_to_hand",
    });
    await daemon.api("POST", `/v1/sessions/${second.id}/poses`, {
      pairs: example.pairs.slice(0, 1),
    });
    await waitFor(
      "the second session with its stop",
      async () =>
        (
          await page.textContent(`#sessions-table tr[data-id="${second.id}"] td:nth-child(4)`, {
            timeout: 500,
          })
        ).trim() === "1",
    );
    await page.fill("#filter", "fixed");
    const filtered = await page.$$eval("#sessions-table tbody tr", (trs) =>
      trs.map((tr) => tr.dataset.id),
    );
    check(filtered.length === 1 && filtered[0] === second.id, "the filter box narrows the list");
    await page.fill("#filter", "");
    await page.click('#sessions-table th[data-sort="pose_count"]');
    const asc = await page.$$eval("#sessions-table tbody tr", (trs) =>
      trs.map((tr) => tr.dataset.id),
    );
    await page.click('#sessions-table th[data-sort="pose_count"]');
    const desc = await page.$$eval("#sessions-table tbody tr", (trs) =>
      trs.map((tr) => tr.dataset.id),
    );
    check(asc[0] === id && desc[0] === second.id, "the columns sort both ways (stops: 0 < 1)");
    // Every session of the page is shown: no fixed-height box that clips rows.
    for (let k = 0; k < 24; k++) {
      await daemon.api("POST", "/v1/sessions", {
        name: `spare ${k}`,
        configuration: "eye_in_hand",
      });
    }
    await waitFor(
      "26 sessions listed",
      async () => (await page.$$("#sessions-table tbody tr")).length === 26,
    );
    const clipped = await page.$eval(
      ".sessions-wrap",
      (el) => el.scrollHeight > el.clientHeight + 1,
    );
    check(!clipped, "the sessions list shows all 26 rows without an inner scroll box");

    // 2. Two stops: still collecting, with the reason in words.
    await daemon.api("POST", `/v1/sessions/${id}/poses`, { pairs: example.pairs.slice(0, 2) });
    await page.click(`#sessions-table tr[data-id="${id}"]`);
    await page.waitForSelector("#session-head [data-testid=state]");
    await waitFor(
      "collecting state",
      async () => (await page.textContent("#session-head [data-testid=state]")) === "collecting",
    );
    const readiness = await page.textContent("[data-testid=readiness]");
    check(
      /not ready/i.test(readiness) && /stop|motion/i.test(readiness),
      `readiness is explained: "${readiness.trim().slice(0, 90)}…"`,
    );
    await fullShot("1-collecting.png");

    // 3. Stops arrive in steps; the state turns to solved.
    const states = new Set();
    for (let n = 2; n < 36; n += 6) {
      await daemon.api("POST", `/v1/sessions/${id}/poses`, {
        pairs: example.pairs.slice(n, n + 6),
      });
      states.add(await page.textContent("#session-head [data-testid=state]"));
      await sleep(700);
    }
    await waitFor("solved state", async () => {
      const s = await daemon.api("GET", `/v1/sessions/${id}`);
      const shown = await page.textContent("#session-head [data-testid=state]");
      states.add(shown);
      return (
        s.state === "solved" &&
        shown === "solved" &&
        Number(await page.textContent("[data-testid=solve-count]")) === s.solve_count
      );
    });
    check(
      states.has("collecting") && states.has("solved"),
      `the state went ${[...states].join(" → ")}`,
    );
    await page.waitForSelector("[data-testid=x-matrix]");

    // 4. The X shown is the API's X (6 decimals shown; data-value holds the full number).
    const api = await daemon.api("GET", `/v1/sessions/${id}/calibration`);
    const shownCells = await page.$$eval("[data-testid=x-matrix] td", (tds) =>
      tds.map((td) => [td.textContent, td.dataset.value]),
    );
    const flat = api.X.matrix.flat();
    // Rotation entries with 6 decimals, the translation column in mm with 3.
    const shownValue = (k) => (k % 4 === 3 && k < 12 ? flat[k] * 1000 : flat[k]);
    const shownTolerance = (k) => (k % 4 === 3 && k < 12 ? 5.000001e-4 : 5.000001e-7);
    const textOk =
      shownCells.length === 16 &&
      shownCells.every(([t], k) => Math.abs(Number(t) - shownValue(k)) <= shownTolerance(k));
    const caption = await page.textContent("[data-testid=x-matrix] caption");
    check(/\(mm\)/.test(caption), `translations are shown in mm ("${caption}")`);
    const valueOk = shownCells.every(([, v], k) => Number(v) === flat[k]);
    check(textOk && valueOk, "the X matrix shown equals the API's X");
    const quatText = await page.textContent("#x-card .kv tr:nth-child(2) td.mono");
    const q = api.X.quaternion;
    const quatShown = [...quatText.matchAll(/-?\d+\.\d+/g)].map((m) => Number(m[0]));
    check(
      quatShown.length === 4 &&
        [q.w, q.x, q.y, q.z].every((v, k) => Math.abs(v - quatShown[k]) < 1e-6),
      "the quaternion shown equals the API's",
    );
    const summary = await page.textContent("#x-card p.muted.small");
    check(
      /from the previous solve/.test(summary) === (api.diagnostics.warm_start === true),
      `the summary says whether the solve started from the previous one ("${summary}")`,
    );
    if (api.uncertainty)
      check(
        await page.isVisible("[data-testid=uncertainty]"),
        "the uncertainty of the refined solve is shown",
      );
    else
      check(
        /no uncertainty/.test(await page.textContent("#uncertainty-card")),
        "the page says why there is no uncertainty (solve not refined)",
      );
    check(
      (await page.$$("#residual-card .bar-chart rect")).length >= 2 * 30,
      "per-stop residual bars are drawn",
    );
    await fullShot("2-solved.png");

    // 5. The vendor formats the page computes parse back to X through the daemon's parser.
    const vendors = await page.evaluate(
      async (M) => (await import("/ui/geometry.js")).vendorFormats(M, "m"),
      api.X.matrix,
    );
    const scratch = await daemon.api("POST", "/v1/sessions", {
      name: "vendor check",
      configuration: "eye_in_hand",
    });
    const camera = {
      matrix: [
        [1, 0, 0, 0],
        [0, 1, 0, 0],
        [0, 0, 1, 0],
        [0, 0, 0, 1],
      ],
    };
    await daemon.api("POST", `/v1/sessions/${scratch.id}/poses`, {
      pairs: vendors.map((v) => ({ robot: { format: v.key, values: v.values }, camera })),
    });
    const parsed = (await daemon.api("GET", `/v1/sessions/${scratch.id}/poses`)).pairs;
    for (const [k, v] of vendors.entries()) {
      const M = parsed[k].canonical.robot.matrix.flat();
      const err = Math.max(...M.map((x, i) => Math.abs(x - flat[i])));
      check(
        err < 1e-9,
        `${v.name} values [${v.values.map((x) => x.toFixed(4)).join(", ")}] parse back to X ` +
          `(max error ${err.toExponential(1)})`,
      );
    }
    await daemon.api("DELETE", `/v1/sessions/${scratch.id}`);
    const kukaShown = await page.textContent(
      '[data-testid=vendors] tr[data-format="kuka"] td.mono',
    );
    const kuka = vendors.find((v) => v.key === "kuka").values;
    const kukaNums = [...kukaShown.matchAll(/-?\d+\.\d+/g)].map((m) => Number(m[0]));
    check(
      kukaNums.length === 6 && kukaNums.every((x, k) => Math.abs(x - kuka[k]) < 1e-3),
      "the KUKA row shows those values",
    );

    // 6. The bad stop is marked as an outlier; excluding it re-solves.
    const before = await daemon.api("GET", `/v1/sessions/${id}`);
    const perPose = api.residuals.per_pose;
    const worst = perPose.reduce((a, b) => (b.rotation_deg > a.rotation_deg ? b : a));
    const flagged = perPose.filter((p) => p.outlier).map((p) => p.index);
    check(
      worst.index === BAD && flagged.includes(BAD),
      `the API flags the bad stop ${BAD} (outliers: ${flagged.join(", ") || "none"})`,
    );
    const shownFlagged = await page.$$eval("[data-testid=stops] tr.outlier", (trs) =>
      trs.map((tr) => Number(tr.dataset.index)),
    );
    check(
      shownFlagged.length === flagged.length && flagged.every((i) => shownFlagged.includes(i)),
      `the page marks the same stops as outliers (${shownFlagged.join(", ")})`,
    );
    check(
      (await page.$$("#residual-card .bar-chart rect.bar.outlier")).length === 2 * flagged.length,
      "their residual bars are drawn as outliers",
    );
    const banner = await page.textContent("[data-testid=readiness]");
    const amber = await page.$eval("[data-testid=readiness]", (el) =>
      el.classList.contains("level-warn"),
    );
    check(
      amber && /Solved, with warnings/.test(banner) && banner.includes(`Stop ${BAD}`),
      `a solve with flagged stops shows the amber "Solved, with warnings" banner listing ` +
        `them: "${banner.trim().slice(0, 120)}…"`,
    );
    await page.click(`[data-testid=stops] tr[data-index="${worst.index}"] .exclude-btn`);
    await waitFor("a re-solve after the exclusion", async () => {
      const s = await daemon.api("GET", `/v1/sessions/${id}`);
      const count = Number(await page.textContent("[data-testid=solve-count]"));
      const row = await page.getAttribute(
        `[data-testid=stops] tr[data-index="${worst.index}"]`,
        "class",
      );
      return (
        s.state === "solved" &&
        s.solve_count > before.solve_count &&
        count === s.solve_count &&
        /excluded/.test(row || "")
      );
    });
    const after = await daemon.api("GET", `/v1/sessions/${id}`);
    const pairAfter = (await daemon.api("GET", `/v1/sessions/${id}/poses`)).pairs[worst.index];
    check(
      pairAfter.excluded === true,
      `stop ${worst.index} (${worst.rotation_deg.toFixed(2)}°) is excluded in the API`,
    );
    check(
      after.solve_count > before.solve_count,
      `excluding re-solved (solves ${before.solve_count} → ${after.solve_count})`,
    );
    const cal2 = await daemon.api("GET", `/v1/sessions/${id}/calibration`);
    check(cal2.pose_count === before.pose_count - 1, "the new calibration leaves the stop out");
    await page.waitForFunction(
      (v) => document.querySelector("[data-testid=x-matrix] td").dataset.value === String(v),
      cal2.X.matrix[0][0],
    );
    check(true, "the X shown follows the new solve");
    await fullShot("3-excluded.png");
    await page.locator("#residual-card").scrollIntoViewIfNeeded();
    await page
      .locator(`[data-testid=stops] tr[data-index="${worst.index}"]`)
      .scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(shots, "3-excluded-stop.png") });

    // 7. Compare methods (recorded solves, then the session's own settings again).
    await page.click("[data-testid=compare]");
    await waitFor(
      "the comparison",
      async () => {
        const t = await page.textContent("[data-testid=compare-table]").catch(() => "");
        return (
          /CDQ/.test(t) &&
          /Tsai/.test(t) &&
          /Park/.test(t) &&
          !(await page.isDisabled("[data-testid=compare]").catch(() => true))
        );
      },
      30000,
    );
    const latestAfterCompare = await daemon.api("GET", `/v1/sessions/${id}/calibration`);
    check(
      latestAfterCompare.method === "idq" && latestAfterCompare.translation_norm === "l2",
      "after comparing, the latest calibration is the session's own method again",
    );
    await page.locator("#compare-card").scrollIntoViewIfNeeded();
    await fullShot("4-compare.png");
    await page.screenshot({ path: path.join(shots, "4-compare-viewport.png") });

    // 7b. The form creates a session from a dataset file; its single solve says so in the history.
    const datasetFile = path.join(tmp, "ten-stops.json");
    fs.writeFileSync(
      datasetFile,
      JSON.stringify({ ...example, name: "uploaded run", pairs: example.pairs.slice(0, 10) }),
    );
    await page.click("#new-session summary");
    await page.setInputFiles("#new-session-form input[name=file]", datasetFile);
    await page.click("#new-session-form button[type=submit]");
    await waitFor(
      "the uploaded session solved",
      async () => {
        const name = await page.textContent("[data-testid=session-name]").catch(() => "");
        const state = await page.textContent("#session-head [data-testid=state]").catch(() => "");
        return name === "uploaded run" && state === "solved";
      },
      30000,
    );
    const hash = await page.evaluate(() => location.hash);
    const uploaded = await daemon.api("GET", `/v1/sessions/${hash.split("/").pop()}`);
    check(
      uploaded.pose_count === 10 && uploaded.configuration === "eye_in_hand",
      "the form created the session with the file's 10 pairs",
    );
    if (uploaded.solve_count === 1) {
      await page.waitForSelector("[data-testid=history-single]", { timeout: 10000 });
      check(
        /One solve so far/.test(await page.textContent("#history-card")),
        "one solve in the history says so instead of drawing empty axes",
      );
    } else {
      check(false, `the single batch gave ${uploaded.solve_count} solves (expected 1)`);
    }
    await fullShot("4b-uploaded.png");
    await page.goto(`${daemon.base}/#/sessions/${id}`);
    await page.waitForSelector("[data-testid=x-matrix]");

    // 8. Idle polling: If-None-Match answered 304, and nothing re-rendered.
    await page.evaluate(() => {
      document.querySelector("#session-head").dataset.marker = "kept";
    });
    const idle304 = notModified;
    await sleep(5000);
    const kept = await page.evaluate(
      () => document.querySelector("#session-head").dataset.marker === "kept",
    );
    check(
      notModified - idle304 >= 2 && kept,
      `idle polls are conditional (${notModified - idle304} answered 304 in 5 s) and ` +
        "re-render nothing",
    );

    // 8b. A stream session: the Streams card shows the estimated clock offset and both angular
    // speeds on the robot clock.
    const streamSession = await daemon.api("POST", "/v1/sessions", {
      name: "arm 2 continuous",
      configuration: "eye_in_hand",
      pairing: "stream",
    });
    const streamPath = `/v1/sessions/${streamSession.id}`;
    const robotSamples = ethStream(
      "robot_arm_complete_bag_color_and_ir_base_link_sr300_hinge.csv",
      false,
    );
    const cameraSamples = ethStream("robot_arm_complete_bag_color_and_ir_target_ir.csv", true);
    await daemon.api("POST", `${streamPath}/streams/robot`, { samples: robotSamples });
    await daemon.api("POST", `${streamPath}/streams/camera`, { samples: cameraSamples });
    await page.goto(`${daemon.base}/#/sessions/${streamSession.id}`);
    await waitFor(
      "the stream session's calibration",
      async () =>
        /estimated/.test(
          (await page.textContent("[data-testid=stream-offset]").catch(() => "")) || "",
        ),
      60000,
    );
    const offsetText = await page.textContent("[data-testid=stream-offset]");
    const curves = await page.$$eval("#stream-card polyline", (lines) => lines.length);
    check(
      /-1[0-9](\.[0-9])? ms ± [0-9.]+ ms \(estimated\)/.test(offsetText) && curves === 2,
      `the Streams card shows the clock offset ("${offsetText}") and ${curves} angular-speed curves`,
    );
    await fullShot("4c-streams.png");
    await page.goto(`${daemon.base}/#/sessions/${id}`);
    await page.waitForSelector("[data-testid=x-matrix]");

    // 9. Disconnected, then recovery.
    await daemon.stop();
    await page.waitForSelector("#connection.conn-disconnected", { timeout: 10000 });
    check(await page.isVisible("#banner"), "the page shows the daemon as disconnected");
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: path.join(shots, "5-disconnected.png") });
    await daemon.start();
    await page.waitForSelector("#connection.conn-connected", { timeout: 10000 });
    check(!(await page.isVisible("#banner")), "the page recovers when the daemon is back");

    // 10. The requests went to the daemon only.
    const foreign = requests.filter(
      (u) => !u.startsWith(`${daemon.base}/`) && !u.startsWith("data:"),
    );
    check(
      requests.length > 0 && foreign.length === 0,
      `all ${requests.length} requests went to the daemon` +
        (foreign.length ? ` (not: ${foreign.slice(0, 3).join(", ")})` : ""),
    );
    const conditional = requests.filter((u) => u.endsWith(`/v1/sessions/${id}`)).length;
    check(
      conditional >= 5,
      `the session was polled (${conditional} requests, ${notModified} answered 304)`,
    );
    check(
      consoleErrors.filter((e) => !/Failed to load resource|ERR_CONNECTION_REFUSED|net::/.test(e))
        .length === 0,
      "no script errors" +
        (consoleErrors.length ? ` (console: ${consoleErrors.slice(0, 2).join(" | ")})` : ""),
    );
    await daemon.stop();

    // 11. With tokens: 401 asks for one; a read token sees everything and gets a clear 403 on
    // exclude.
    const config = path.join(tmp, "tokens.json");
    fs.writeFileSync(
      config,
      JSON.stringify({
        tokens: [
          { token: "reader-token", role: "read", name: "dashboard" },
          { token: "writer-token", role: "write", name: "cell" },
        ],
      }),
    );
    daemon = new Daemon(port, dbPath, ["--config", config]);
    await daemon.start();
    const publicFiles = await Promise.all(
      ["/", "/ui/app.js", "/ui/style.css"].map((f) =>
        fetch(`${daemon.base}${f}`).then((r) => r.status),
      ),
    );
    const apiNoToken = (await fetch(`${daemon.base}/v1/sessions`)).status;
    check(
      publicFiles.every((st) => st === 200) && apiNoToken === 401,
      "with tokens the page and its files stay public, the API does not",
    );
    await page.evaluate(() => sessionStorage.clear());
    await page.goto(`${daemon.base}/#/sessions/${id}`);
    await page.waitForSelector("#connection.conn-unauthorized", { timeout: 10000 });
    check(
      /token/i.test(await page.textContent("#banner")),
      "without a token the page asks for one (401)",
    );
    await page.fill("#token-input", "reader-token");
    await page.click("#token-form button[type=submit]");
    await page.waitForSelector("[data-testid=x-matrix]", { timeout: 10000 });
    check(
      (await page.evaluate(() => sessionStorage.getItem("handeye.token"))) === "reader-token",
      "the token is kept in sessionStorage",
    );
    const other = perPose.find((p) => p.index !== worst.index);
    await page.click(`[data-testid=stops] tr[data-index="${other.index}"] .exclude-btn`);
    await page.waitForSelector("#session-head .action-msg.level-bad", { timeout: 10000 });
    const msg = await page.textContent("#session-head .action-msg");
    check(
      /write role/.test(msg),
      `a read token's exclude is refused clearly: "${msg.slice(0, 80)}…"`,
    );
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: path.join(shots, "6-read-token-403.png") });
    const foreign2 = requests.filter(
      (u) => !u.startsWith(`${daemon.base}/`) && !u.startsWith("data:"),
    );
    check(foreign2.length === 0, "still no request to any other host");
  } finally {
    if (context) await context.close().catch(() => {});
    await daemon.stop().catch(() => {});
    fs.rmSync(tmp, { recursive: true, force: true });
  }
}

main().then(
  () => {
    console.log(`screenshots: ${shots}`);
    console.log(`${passes} passed, ${failures} failed`);
    console.log(`time: ${((Date.now() - started) / 1000).toFixed(1)} s`);
    process.exit(failures ? 1 : 0);
  },
  (e) => {
    console.log(`FAIL ${e.stack || e}`);
    console.log(`${passes} passed, ${failures + 1} failed`);
    process.exit(1);
  },
);
