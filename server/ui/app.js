// The dashboard's controller: the sessions list, the selected session (from the URL's hash,
// #/sessions/{id}), polling every 2 s (the session with If-None-Match, so an unchanged session
// costs a 304 and no work), the connection and token state, and the actions (exclude a stop,
// solve, compare methods).

import {
  ApiError,
  get,
  getAll,
  getToken,
  onConnectionChange,
  request,
  sessionPath,
  setToken,
} from "./api.js";
import { loadGuidance } from "./guidance.js";
import { loadStreams } from "./streams.js";
import { setUpCreateForm } from "./create.js";
import {
  computeCoverage,
  configName,
  fmtDeg,
  fmtLen,
  h,
  relativeTime,
  renderSession,
  stateBadge,
  timeEl,
} from "./views.js";

const POLL_MS = 2000;

const state = {
  sessions: [],
  listEtag: null, // the session list's ETag: an unchanged list answers 304
  sort: { key: "updated_at", dir: -1 },
  filter: "",
  selectedId: null,
  etag: null,
  model: null,
  lastError: null,
};

const $ = (sel) => document.querySelector(sel);

// ---------------------------------------------------------------- connection and token

const CONNECTION_TEXT = {
  connected: "connected",
  disconnected: "disconnected",
  unauthorized: "token needed",
  forbidden: "forbidden",
  unknown: "connecting…",
};

onConnectionChange((conn, detail) => {
  const pill = $("#connection");
  pill.className = `pill conn-${conn}`;
  pill.textContent = CONNECTION_TEXT[conn] || conn;
  const banner = $("#banner");
  if (conn === "connected") {
    banner.hidden = true;
    // Coming back (after the daemon or a token was away): reload everything.
    state.etag = null;
    state.listEtag = null;
  } else if (conn === "disconnected") {
    showBanner(
      "bad",
      "The daemon is not answering. Retrying every 2 s; what you see is the last state received.",
    );
  } else if (conn === "unauthorized") {
    showBanner(
      "warn",
      `The daemon needs an API token${detail ? ` (${detail})` : ""}: enter a token with the ` +
        "read role above.",
    );
  } else if (conn === "forbidden") {
    showBanner("warn", `The token's role is too low${detail ? `: ${detail}` : "."}`);
  }
  document.body.classList.toggle("offline", conn === "disconnected");
});

function showBanner(level, text) {
  const banner = $("#banner");
  banner.className = `banner level-${level}`;
  banner.textContent = text;
  banner.hidden = false;
}

function setUpToken() {
  const input = $("#token-input");
  input.value = getToken();
  $("#token-form").addEventListener("submit", (e) => {
    e.preventDefault();
    setToken(input.value.trim());
    state.etag = null;
    state.listEtag = null;
    poll();
  });
  $("#token-clear").addEventListener("click", () => {
    input.value = "";
    setToken("");
    state.etag = null;
    state.listEtag = null;
    poll();
  });
}

// ---------------------------------------------------------------- sessions list

const SORT_VALUE = {
  name: (s) => (s.name || "").toLowerCase(),
  configuration: (s) => s.configuration,
  state: (s) => s.state,
  pose_count: (s) => s.pose_count,
  usable_motion_count: (s) => s.usable_motion_count,
  rms_rot: (s) => s.latest_solve?.residuals?.rotation_deg?.rms ?? Infinity,
  rms_trans: (s) => s.latest_solve?.residuals?.translation?.rms ?? Infinity,
  updated_at: (s) => s.updated_at,
};

// -1, 0 or 1 as x sorts before, with or after y.
function compareValues(x, y) {
  if (x < y) return -1;
  return x > y ? 1 : 0;
}

// A column header's sort marks: data-dir for the style, aria-sort for assistive technology.
function sortMarks(sorted, dir) {
  if (!sorted) return { dir: "", aria: "none" };
  return dir > 0 ? { dir: "asc", aria: "ascending" } : { dir: "desc", aria: "descending" };
}

// "12", or "3 of 12" while a filter hides some; nothing while there are no sessions.
function sessionCountText(shownCount, totalCount) {
  if (totalCount === 0) return "";
  return shownCount === totalCount ? String(totalCount) : `${shownCount} of ${totalCount}`;
}

function renderList() {
  const q = state.filter.trim().toLowerCase();
  const shown = state.sessions.filter(
    (s) =>
      !q ||
      [s.name, s.id, s.configuration, configName(s.configuration), s.state].some((v) =>
        (v || "").toLowerCase().includes(q),
      ),
  );
  const { key, dir } = state.sort;
  const value = SORT_VALUE[key];
  shown.sort((a, b) => {
    const x = value(a);
    const y = value(b);
    return compareValues(x, y) * dir;
  });
  for (const th of document.querySelectorAll("#sessions-table th[data-sort]")) {
    const marks = sortMarks(th.dataset.sort === key, dir);
    th.classList.toggle("sorted", th.dataset.sort === key);
    th.dataset.dir = marks.dir;
    th.setAttribute("aria-sort", marks.aria);
  }
  $("#session-count").textContent = sessionCountText(shown.length, state.sessions.length);
  $("#sessions-empty").hidden = state.sessions.length > 0;
  const tbody = $("#sessions-table tbody");
  tbody.replaceChildren(
    ...shown.map((s) => {
      const r = s.latest_solve?.residuals;
      return h(
        "tr",
        {
          "data-id": s.id,
          class: s.id === state.selectedId ? "selected" : "",
          tabindex: 0,
          onclick: () => select(s.id),
          onkeydown: (e) => {
            if (e.key === "Enter") select(s.id);
          },
        },
        h(
          "td",
          {},
          h("a", { href: `#/sessions/${s.id}`, class: "session-link" }, s.name || "(unnamed)"),
          h("div", { class: "muted small mono" }, s.id),
        ),
        h("td", {}, configName(s.configuration)),
        h("td", { title: s.state_reason || s.readiness?.reason || "" }, stateBadge(s.state)),
        h(
          "td",
          { class: "num" },
          s.pose_count,
          s.excluded_count ? h("span", { class: "muted" }, ` (−${s.excluded_count})`) : null,
        ),
        h("td", { class: "num" }, s.usable_motion_count),
        h("td", { class: "num" }, r?.rotation_deg ? fmtDeg(r.rotation_deg.rms) : "—"),
        h(
          "td",
          { class: "num" },
          r?.translation ? fmtLen(r.translation.rms, r.translation.unit || s.units.length) : "—",
        ),
        h("td", {}, timeEl(s.updated_at)),
      );
    }),
  );
}

function setUpList() {
  $("#filter").addEventListener("input", (e) => {
    state.filter = e.target.value;
    renderList();
  });
  for (const th of document.querySelectorAll("#sessions-table th[data-sort]")) {
    th.tabIndex = 0;
    const sortBy = () => {
      const key = th.dataset.sort;
      state.sort =
        state.sort.key === key
          ? { key, dir: -state.sort.dir }
          : { key, dir: key === "updated_at" ? -1 : 1 };
      renderList();
    };
    th.addEventListener("click", sortBy);
    th.addEventListener("keydown", (e) => {
      if (e.key === "Enter") sortBy();
    });
  }
}

async function pollList() {
  const res = await get("/v1/sessions?limit=1000", { etag: state.listEtag });
  if (res.status === 304) return; // nothing changed: no work
  state.listEtag = res.etag;
  state.sessions = res.body.sessions;
  renderList();
}

// ---------------------------------------------------------------- the selected session

function select(id) {
  if (location.hash !== `#/sessions/${id}`) location.hash = `#/sessions/${id}`;
}

function fromHash() {
  const m = location.hash.match(/^#\/sessions\/([A-Za-z0-9_-]{1,64})$/);
  const id = m ? m[1] : null;
  if (id === state.selectedId) return;
  state.selectedId = id;
  state.etag = null;
  state.model = null;
  $("#session-view").hidden = !id;
  $("#session-view").replaceChildren();
  document.body.classList.toggle("has-session", Boolean(id));
  renderList();
  if (id) poll();
}

function emptyModel(session) {
  return {
    session,
    calibration: null,
    calibrationNote: "",
    pairs: [],
    solves: [],
    coverage: null,
    compare: { running: false, progress: "", docs: [], error: "" },
    busy: {},
    actionMessage: null,
  };
}

// What the calibration card says while there is no calibration to show: the daemon's error, or
// why there is none yet.
function noCalibrationNote(calibration, session) {
  if (calibration && calibration.error) return calibration.error.message;
  if (session.readiness.ready) return "Ready: the first solve is queued or running.";
  return `No calibration yet: ${session.readiness.reason}.`;
}

// The calibration shown describes fewer data than the session holds: a solve is due or running.
function calibrationIsStale(calibration, session, pairs) {
  if (!calibration) return false;
  if (session.stream) {
    const solved = calibration.stream ? calibration.stream.camera_samples : 0;
    return solved !== session.stream.camera_samples;
  }
  return calibration.pose_count !== pairs.filter((p) => !p.excluded).length;
}

async function pollSession() {
  const id = state.selectedId;
  let res;
  try {
    res = await get(sessionPath(id), { etag: state.etag });
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) {
      $("#session-view").replaceChildren(
        h("section", { class: "card" }, h("p", { class: "empty" }, `No session ${id} (deleted?).`)),
      );
      state.model = null;
      return;
    }
    throw e;
  }
  if (res.status === 304 || id !== state.selectedId) return; // unchanged: no work
  const session = res.body;
  const [calibration, pairs, solves, guidance, streams] = await Promise.all([
    session.solve_count > 0
      ? get(`${sessionPath(id)}/calibration`)
          .then((r) => r.body)
          .catch((e) => ({ error: e }))
      : null,
    getAll(`${sessionPath(id)}/poses`, "pairs"),
    getAll(`${sessionPath(id)}/solves`, "solves", 1000),
    loadGuidance(session),
    loadStreams(session),
  ]);
  if (id !== state.selectedId) return;
  const model = state.model && state.model.session.id === id ? state.model : emptyModel(session);
  model.session = session;
  model.pairs = pairs;
  model.solves = solves;
  model.guidance = guidance;
  model.streams = streams;
  if (calibration && !calibration.error) {
    model.calibration = calibration;
    model.calibrationNote = "";
  } else {
    model.calibration = null;
    model.calibrationNote = noCalibrationNote(calibration, session);
  }
  model.calibrationStale = calibrationIsStale(model.calibration, session, pairs);
  model.coverage = computeCoverage(session, pairs);
  state.model = model;
  state.etag = res.etag;
  render();
}

function render() {
  if (!state.model) return;
  const root = $("#session-view");
  root.hidden = false;
  renderSession(root, state.model, actions);
  root.dataset.revision = String(state.model.session.revision);
}

function actionError(e, what) {
  if (e instanceof ApiError && e.status === 403)
    return `${what} needs a token with the write role: ${e.message}`;
  if (e instanceof ApiError && e.status === 401)
    return `${what} needs an API token: enter one above.`;
  return `${what} failed: ${e.message}`;
}

const actions = {
  async setExcluded(index, excluded) {
    const model = state.model;
    const id = model.session.id;
    model.busy.pose = index;
    model.actionMessage = null;
    render();
    try {
      await request("PATCH", `${sessionPath(id)}/poses/${index}`, { body: { excluded } });
      if (!model.session.auto_solve.enabled) {
        await request("POST", `${sessionPath(id)}/solve`, { body: {} }).catch((e) => {
          if (!(e instanceof ApiError && e.status === 409)) throw e;
        });
      }
      const what = excluded ? "excluded" : "included again";
      const next = model.session.auto_solve.enabled
        ? "the daemon re-solves in the background"
        : "re-solved";
      model.actionMessage = { level: "info", text: `Stop ${index} ${what}; ${next}.` };
    } catch (e) {
      model.actionMessage = {
        level: "bad",
        text: actionError(e, excluded ? "Excluding a stop" : "Including a stop"),
      };
    } finally {
      model.busy.pose = undefined;
    }
    state.etag = null;
    render();
    poll();
  },

  async solveNow() {
    const model = state.model;
    model.busy.solve = true;
    model.actionMessage = null;
    render();
    try {
      await request("POST", `${sessionPath(model.session.id)}/solve`, { body: {} });
      model.actionMessage = {
        level: "info",
        text: "Solved; the solve is recorded in the history.",
      };
    } catch (e) {
      model.actionMessage = { level: "bad", text: actionError(e, "Solving") };
    } finally {
      model.busy.solve = false;
    }
    state.etag = null;
    poll();
  },

  async compareMethods() {
    const model = state.model;
    const s = model.session;
    // CDQ, Tsai-Lenz, Park-Martin, IDQ with both translation norms and a refinement (those the
    // session's own settings do not already give), then the session's own settings, last, so
    // that the latest calibration stays the session's method.
    const runs = [
      { method: "cdq", refine: false },
      { method: "tsai", refine: false },
      { method: "park", refine: false },
    ];
    if (s.solver.method !== "idq")
      runs.push(
        { method: "idq", translation_norm: "l2", refine: false },
        { method: "idq", translation_norm: "linf", refine: false },
      );
    else
      runs.push({
        method: "idq",
        translation_norm: s.solver.translation_norm === "l2" ? "linf" : "l2",
        refine: false,
      });
    if (!s.solver.refine) runs.push({ method: "idq", translation_norm: "l2", refine: true });
    runs.push({ ...s.solver });
    model.compare = { running: true, progress: `0/${runs.length}`, docs: [], error: "" };
    render();
    try {
      for (let k = 0; k < runs.length; k++) {
        model.compare.progress = `${k + 1}/${runs.length}`;
        render();
        const { body } = await request("POST", `${sessionPath(s.id)}/solve`, { body: runs[k] });
        model.compare.docs.push(body);
      }
    } catch (e) {
      model.compare.error = actionError(e, "Comparing methods");
    } finally {
      model.compare.running = false;
    }
    state.etag = null;
    poll();
  },
};

// ---------------------------------------------------------------- polling

let timer = null;
let polling = false;

async function poll() {
  clearTimeout(timer);
  if (polling) {
    timer = setTimeout(poll, 100);
    return;
  }
  polling = true;
  try {
    await pollList();
    if (state.selectedId) await pollSession();
  } catch (e) {
    state.lastError = e;
    if (!(e instanceof ApiError)) console.error(e);
  } finally {
    polling = false;
    timer = setTimeout(poll, POLL_MS);
  }
}

// Relative times ("12 s ago") kept fresh without re-rendering.
setInterval(() => {
  for (const el of document.querySelectorAll("time[data-rel]")) {
    if (el.dataset.rel) el.textContent = relativeTime(el.dataset.rel);
  }
}, 5000);

setUpToken();
setUpList();
setUpCreateForm((id) => {
  state.listEtag = null;
  select(id);
  poll();
});
window.addEventListener("hashchange", fromHash);
fromHash();
poll();
