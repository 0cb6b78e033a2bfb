// The session view: DOM built from the session, its latest calibration, its pairs and its solve
// history. Pure rendering: every action goes back to app.js through `actions`.

import { barChart, drawAxisSphere, lineChart } from "./charts.js";
import {
  axisCoverage,
  motionAxes,
  quaternionOf,
  rotationOf,
  rotationVectorOf,
  transformDistance,
  translationOf,
  vendorFormats,
  DEG,
} from "./geometry.js";
import { guidanceCard } from "./guidance.js";
import { streamCard } from "./streams.js";

// ---------------------------------------------------------------- small DOM and format helpers

export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "class") el.className = v;
    else if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
    else if (k === "dataset") Object.assign(el.dataset, v);
    else if (k === "style")
      el.style.cssText = v; // CSSOM: allowed by the page's CSP
    else el.setAttribute(k, v === true ? "" : String(v));
  }
  for (const c of children.flat()) {
    if (c === undefined || c === null || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

export function fmt(v, digits = 3) {
  if (v === null || v === undefined || Number.isNaN(v)) return "—";
  if (!Number.isFinite(v)) return String(v);
  const s = v.toFixed(digits);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s;
}

// Lengths are shown in millimetres whatever the session's unit (`unit`, "m" or "mm"): a cell's
// offsets and residuals read best in mm. Copy buttons copy the mm values shown.
const MM_PER_UNIT = { m: 1000, mm: 1 };
export const toMm = (v, unit) => v * (MM_PER_UNIT[unit] ?? 1);
export const fmtLen = (v, unit) => {
  if (v === null || v === undefined) return "—";
  return `${fmt(toMm(v, unit), 3)} mm`;
};
// A 4x4 matrix with its translation column in mm.
const matrixInMm = (M, unit) =>
  M.map((row, r) => row.map((v, c) => (c === 3 && r < 3 ? toMm(v, unit) : v)));
// Angles in degrees, with five decimals below 0.01°.
export const fmtDeg = (v) => {
  if (v === null || v === undefined) return "—";
  return `${fmt(v, v < 0.01 ? 5 : 3)}°`;
};

export function relativeTime(iso) {
  if (!iso) return "—";
  const s = (Date.now() - Date.parse(iso)) / 1000;
  if (!Number.isFinite(s)) return iso;
  if (s < 5) return "just now";
  if (s < 60) return `${Math.round(s)} s ago`;
  if (s < 3600) return `${Math.round(s / 60)} min ago`;
  if (s < 86400) return `${Math.round(s / 3600)} h ago`;
  return new Date(iso).toLocaleDateString();
}

export const timeEl = (iso) =>
  h(
    "time",
    { datetime: iso, title: iso ? new Date(iso).toLocaleString() : "", "data-rel": iso || "" },
    relativeTime(iso),
  );

export const METHOD_NAMES = {
  idq: "IDQ",
  cdq: "CDQ (Daniilidis)",
  tsai: "Tsai–Lenz",
  park: "Park–Martin",
  refined: "Refined (ML)",
};
const methodName = (method) => METHOD_NAMES[method] || method;
// IDQ's translation norm: "l2", or "linf" for L∞.
const normName = (norm) => (norm === "l2" ? "L2" : "L∞");

// The session's solver settings: "IDQ, L2 translation, refined".
function solverSummary(solver) {
  let text = methodName(solver.method);
  if (solver.method === "idq") text += `, ${normName(solver.translation_norm)} translation`;
  if (solver.refine) text += ", refined";
  return text;
}

// What produced a calibration: "IDQ (L∞), refined · 12 stops · 11 motions used", "refined from
// the previous solve" where the refinement started from it (a warm start).
function calibrationSummary(cal) {
  let text = methodName(cal.method);
  if (cal.translation_norm) text += ` (${normName(cal.translation_norm)})`;
  if (cal.refined) {
    text += cal.diagnostics?.warm_start ? ", refined from the previous solve" : ", refined";
  }
  return `${text} · ${cal.pose_count} stops · ${cal.motions_used} motions used`;
}

// A solve's method in the history table: "IDQ L2", "Tsai–Lenz".
function solveMethodText(sv) {
  const name = methodName(sv.method);
  return sv.translation_norm ? `${name} ${normName(sv.translation_norm)}` : name;
}
const CONFIG_NAMES = { eye_in_hand: "eye-in-hand", eye_to_hand: "eye-to-hand" };
export const configName = (c) => CONFIG_NAMES[c] || c;
export const stateBadge = (state) =>
  h("span", { class: `state state-${state}`, "data-testid": "state" }, state);

const capitalise = (s) => (s ? s[0].toUpperCase() + s.slice(1) : s);

export function copyButton(text, label = "Copy") {
  const btn = h(
    "button",
    { type: "button", class: "btn btn-small copy", title: `Copy: ${text}` },
    label,
  );
  btn.addEventListener("click", async () => {
    let ok = false;
    try {
      await navigator.clipboard.writeText(text);
      ok = true;
    } catch {
      // No clipboard API outside a secure context: the old way.
      const area = h("textarea", { class: "offscreen" });
      area.value = text;
      document.body.append(area);
      area.select();
      try {
        ok = document.execCommand("copy");
      } catch {
        ok = false;
      }
      area.remove();
    }
    btn.textContent = ok ? "Copied" : "Copy failed";
    btn.classList.toggle("copied", ok);
    setTimeout(() => {
      btn.textContent = label;
      btn.classList.remove("copied");
    }, 1500);
  });
  return btn;
}

const card = (title, attrs, ...children) =>
  h(
    "section",
    { class: `card ${attrs.class || ""}`, id: attrs.id },
    h("div", { class: "card-head" }, h("h2", {}, title), attrs.extra),
    ...children,
  );

const frames = (configuration) =>
  configuration === "eye_to_hand"
    ? {
        X: "X = T_base_cam",
        Xwhat: "the camera in the robot base frame",
        Y: "Y = T_flange_target",
        Ywhat: "the target on the flange",
        axesFrame: "base",
      }
    : {
        X: "X = T_flange_cam",
        Xwhat: "the camera in the flange frame",
        Y: "Y = T_base_target",
        Ywhat: "the target in the robot base frame",
        axesFrame: "flange",
      };

// ---------------------------------------------------------------- the view

// model: {session, calibration, calibrationNote, pairs, solves, compare, actionMessage, busy}
export function renderSession(root, model, actions) {
  const scrolls = [...root.querySelectorAll("[data-keep-scroll]")].map((el) => [
    el.dataset.keepScroll,
    el.scrollTop,
  ]);
  root.replaceChildren();
  const s = model.session;
  const f = frames(s.configuration);
  const unit = s.units.length;
  root.append(headCard(s, model, actions));
  if (model.streams) root.append(streamCard(model.streams, model.calibration));
  if (model.calibration) {
    root.append(
      h(
        "div",
        { class: "grid two" },
        xCard(model.calibration, s, f, model),
        yCard(model.calibration, f),
      ),
    );
  } else {
    root.append(
      card(
        "Calibration",
        { class: "muted-card" },
        h("p", { class: "empty" }, model.calibrationNote || "No calibration yet."),
      ),
    );
  }
  // A stream session has no stops of its own: its Streams card stands for the motion coverage.
  const coverage = model.streams ? null : coverageCard(s, model, f);
  root.append(h("div", { class: "grid two" }, coverage, uncertaintyCard(model.calibration, unit)));
  root.append(guidanceCard(s, model.guidance));
  root.append(residualCard(s, model, actions, unit));
  root.append(historyCard(model, unit));
  root.append(compareCard(s, model, actions, unit));
  for (const [key, top] of scrolls) {
    const el = root.querySelector(`[data-keep-scroll="${key}"]`);
    if (el) el.scrollTop = top;
  }
  const canvas = root.querySelector("#coverage-canvas");
  if (canvas)
    drawAxisSphere(canvas, model.coverage ? model.coverage.axes : [], { frame: f.axesFrame });
}

// The head card's banner: its level (good, info, warn, bad) and headline, from the session's state
// and readiness.
function readinessHeadline(s, ready, hasWarnings) {
  const banner = (level, headline) => ({ level, headline });
  if (s.state === "solved" && hasWarnings) return banner("warn", "Solved, with warnings");
  if (s.state === "solved") return banner("good", "Solved: X is available");
  if (s.state === "inconsistent") {
    return banner("bad", "Refused: the robot's and the camera's length units disagree");
  }
  if (s.state === "degenerate") return banner("bad", "The motions cannot determine X");
  if (s.state === "failed") return banner("bad", "The latest solve failed");
  if (s.state === "solving") return banner("info", "Solving…");
  if (ready.ready && s.auto_solve.enabled) {
    return banner("info", "Ready: the daemon solves in the background");
  }
  if (ready.ready) return banner("info", "Ready: solve when you like (auto-solve is off)");
  return banner("warn", "Not ready yet");
}

function headCard(s, model, actions) {
  const ready = s.readiness || { ready: false, reason: "" };
  const warnings = (s.diagnostics && s.diagnostics.warnings) || [];
  const flagged = flaggedStops(model.calibration);
  const calibrationWarnings = model.calibration?.diagnostics?.warnings || [];
  const allWarnings = [...new Set([...warnings, ...calibrationWarnings])];
  const hasWarnings = flagged.length > 0 || allWarnings.length > 0;
  const { level, headline } = readinessHeadline(s, ready, hasWarnings);
  const reasons = [];
  if (!ready.ready && ready.reason) reasons.push(capitalise(ready.reason) + ".");
  if (s.state_reason && s.state_reason !== ready.reason)
    reasons.push(capitalise(s.state_reason) + ".");
  const d = s.diagnostics || {};
  const latest = s.latest_solve;
  const facts = [
    ["Configuration", `${configName(s.configuration)} (${frames(s.configuration).X})`],
    ["Solver", solverSummary(s.solver)],
    ["Pairing", s.pairing === "consecutive" ? "consecutive stops" : "all stop pairs"],
    [
      "Auto-solve",
      s.auto_solve.enabled
        ? `on (motions ≥ ${s.auto_solve.min_rotation_deg}°, axes ≥ ` +
          `${s.auto_solve.min_axis_angle_deg}° apart)`
        : "off",
    ],
    [
      "Stops",
      h(
        "span",
        { "data-testid": "pose-count" },
        `${s.pose_count}${s.excluded_count ? ` (${s.excluded_count} excluded)` : ""}`,
      ),
    ],
    ["Usable motions", `${s.usable_motion_count} of ${s.motion_count}`],
    ["Solves", h("span", { "data-testid": "solve-count" }, String(s.solve_count ?? 0))],
    ["Last change", timeEl(s.updated_at)],
  ];
  const diag =
    d.conditioning !== undefined && s.pose_count >= 3
      ? h(
          "p",
          { class: "diag" },
          h(
            "span",
            {
              title:
                "σ3/σ1 of the stacked motion matrix: about sin(φ/2) for two axes φ apart; " +
                "near 0 means the rotation is poorly determined",
            },
            `conditioning ${fmt(d.conditioning, 3)}`,
          ),
          " · ",
          h(
            "span",
            { title: "the widest angle between the rotation axes of two usable motions" },
            `widest axis separation ${fmt(d.max_axis_angle_deg, 1)}°`,
          ),
          " · ",
          h(
            "span",
            {
              title:
                "smallest singular value of the stacked (R_A − I): near 0 means the " +
                "translation is undetermined",
            },
            `translation rank σ ${fmt(d.translation_rank_sv, 3)}`,
          ),
        )
      : null;
  return h(
    "section",
    { class: "card head-card", id: "session-head" },
    h(
      "div",
      { class: "head-row" },
      h(
        "div",
        {},
        h("h1", { "data-testid": "session-name" }, s.name || "(unnamed session)"),
        h("div", { class: "sub" }, h("code", {}, s.id), " · created ", timeEl(s.created_at)),
      ),
      h(
        "div",
        { class: "head-actions" },
        stateBadge(s.state),
        h(
          "button",
          {
            type: "button",
            class: "btn",
            onclick: () => actions.solveNow(),
            disabled: model.busy.solve || !ready.ready,
            title:
              "POST /v1/sessions/{id}/solve with the session's settings (needs a write " +
              "token); recorded in the history",
          },
          model.busy.solve ? "Solving…" : "Solve now",
        ),
      ),
    ),
    h(
      "div",
      { class: `readiness level-${level}`, "data-testid": "readiness" },
      h("strong", {}, headline),
      reasons.map((r) => h("p", {}, r)),
      warningList(flagged, allWarnings, s.units.length),
    ),
    model.actionMessage
      ? h("p", { class: `action-msg level-${model.actionMessage.level}` }, model.actionMessage.text)
      : null,
    h(
      "dl",
      { class: "facts" },
      facts.map(([k, v]) => h("div", {}, h("dt", {}, k), h("dd", {}, v))),
    ),
    diag,
    latest && latest.residuals
      ? h(
          "p",
          { class: "diag" },
          `Latest solve #${latest.number} (${latest.trigger}, ${methodName(latest.method)}) `,
          timeEl(latest.created_at),
        )
      : null,
  );
}

// The stops a solve flagged as outliers: [{index, id, rotation_deg, translation}].
function flaggedStops(calibration) {
  const perPose = calibration?.residuals?.per_pose || [];
  return perPose.filter((p) => p.outlier);
}

function warningList(flagged, warnings, unit) {
  if (flagged.length === 0 && warnings.length === 0) return null;
  const stopItem = (p) => {
    const name = p.id ? `Stop ${p.index} (${p.id})` : `Stop ${p.index}`;
    const size = `${fmtDeg(p.rotation_deg)}, ${fmtLen(p.translation, unit)}`;
    return h("li", { class: "flagged" }, `${name} flagged as an outlier (${size}): left out of X.`);
  };
  return h(
    "ul",
    { class: "warnings", "data-testid": "warnings" },
    flagged.map(stopItem),
    warnings.map((w) => h("li", {}, w)),
  );
}

// Rotation entries as given, the translation column (r < 3, c = 3) in mm; data-value keeps the
// document's number.
function matrixTable(M, unit, testid) {
  const cell = (v, r, c) => {
    const translation = c === 3 && r < 3;
    const text = translation ? fmt(toMm(v, unit), 3) : fmt(v, 6);
    return h("td", { "data-value": String(v), class: translation ? "t" : "" }, text);
  };
  return h(
    "table",
    { class: "matrix", "data-testid": testid },
    h(
      "tbody",
      {},
      M.map((row, r) =>
        h(
          "tr",
          {},
          row.map((v, c) => cell(v, r, c)),
        ),
      ),
    ),
    h("caption", {}, "rotation | translation (mm)"),
  );
}

function valueRow(label, text, copyText, extra) {
  return h(
    "tr",
    {},
    h("th", {}, label),
    h("td", { class: "mono" }, text, extra ? h("span", { class: "muted" }, ` ${extra}`) : null),
    h("td", { class: "copy-cell" }, copyButton(copyText)),
  );
}

function transformRows(T, unit) {
  const q = T.quaternion;
  const rv = T.rotation_vector;
  const angle = Math.hypot(...rv) * DEG;
  const tMm = T.translation.map((v) => toMm(v, unit));
  return [
    valueRow("translation", `[${tMm.map((v) => fmt(v, 3)).join(", ")}]`, JSON.stringify(tMm), "mm"),
    valueRow(
      "quaternion",
      `w ${fmt(q.w, 7)}  x ${fmt(q.x, 7)}  y ${fmt(q.y, 7)}  z ${fmt(q.z, 7)}`,
      JSON.stringify([q.w, q.x, q.y, q.z]),
    ),
    valueRow(
      "rotation vector",
      `[${rv.map((v) => fmt(v, 6)).join(", ")}]`,
      JSON.stringify(rv),
      `rad · ${fmt(angle, 3)}°`,
    ),
  ];
}

function xCard(cal, s, f, model) {
  const X = cal.X;
  const unit = X.length_unit;
  const vendors = vendorFormats(X.matrix, unit);
  const latest = s.latest_solve;
  return card(
    f.X,
    { id: "x-card", extra: h("span", { class: "muted" }, f.Xwhat) },
    h(
      "p",
      { class: "muted small" },
      calibrationSummary(cal),
      latest ? ` · solve #${latest.number}` : "",
      model.calibrationStale
        ? h("span", { class: "stale" }, " · older than the current stops")
        : null,
    ),
    observabilityNote(cal, unit),
    h(
      "div",
      { class: "matrix-row" },
      matrixTable(X.matrix, unit, "x-matrix"),
      copyButton(JSON.stringify(matrixInMm(X.matrix, unit)), "Copy matrix (mm)"),
    ),
    h("table", { class: "kv" }, h("tbody", {}, transformRows(X, unit))),
    h("h3", {}, "Robot controller formats"),
    h(
      "table",
      { class: "table vendors", "data-testid": "vendors" },
      h(
        "tbody",
        {},
        vendors.map((v) => {
          const values = v.values.map((x, k) => fmt(x, v.digits[k]));
          return h(
            "tr",
            { "data-format": v.key },
            h("th", {}, v.name, h("div", { class: "muted small" }, v.units)),
            h(
              "td",
              { class: "mono" },
              v.labels.map((l, k) =>
                h("span", { class: "vv" }, h("span", { class: "vl" }, l), values[k]),
              ),
            ),
            h("td", { class: "copy-cell" }, copyButton(values.join(", "))),
          );
        }),
      ),
    ),
  );
}

// Four-axis data (issue 14): X's translation along the rotation axis is not determined; say so and
// how to fix it.
function observabilityNote(cal, unit) {
  const o = cal.observability;
  if (!o || o.complete !== false) return null;
  const axis = (o.axis || []).map((v) => fmt(v, 3)).join(", ");
  return h(
    "div",
    { class: "readiness level-warn", "data-testid": "observability" },
    h(
      "strong",
      {},
      "X is not complete: its translation along the rotation axis is unknown (set to 0)",
    ),
    h(
      "p",
      {},
      `Every robot rotation is about one axis [${axis}] (a four-axis robot, e.g. SCARA), so ` +
        "the data cannot tell the camera's offset along it.",
    ),
    h(
      "p",
      {},
      "To fix: measure one offset along the axis and give it as a constraint, in ",
      unit,
      ": X's (",
      h("code", {}, `"constraints": {"x_translation_along_axis": v}`),
      ") or the target's (",
      h("code", {}, `"y_translation_along_axis"`),
      "), when creating the session or in ",
      h("code", {}, "POST /v1/sessions/{id}/solve"),
      ".",
    ),
  );
}

function yCard(cal, f) {
  const Y = cal.Y;
  return card(
    f.Y,
    { id: "y-card", extra: h("span", { class: "muted" }, f.Ywhat) },
    h(
      "div",
      { class: "matrix-row" },
      matrixTable(Y.matrix, Y.length_unit, "y-matrix"),
      copyButton(JSON.stringify(matrixInMm(Y.matrix, Y.length_unit)), "Copy matrix (mm)"),
    ),
    h("table", { class: "kv" }, h("tbody", {}, transformRows(Y, Y.length_unit))),
    statsTable(cal.residuals, Y.length_unit),
  );
}

function statsTable(r, unit) {
  if (!r) return null;
  const row = (label, st, isDeg) =>
    st
      ? h(
          "tr",
          {},
          h("th", {}, label),
          ...["rms", "mean", "max"].map((k) =>
            h("td", { class: "num" }, isDeg ? fmtDeg(st[k]) : fmtLen(st[k], unit)),
          ),
        )
      : null;
  return h(
    "div",
    {},
    h("h3", {}, "Residuals"),
    h(
      "table",
      { class: "table stats" },
      h(
        "thead",
        {},
        h(
          "tr",
          {},
          h("th", {}),
          h("th", { class: "num" }, "RMS"),
          h("th", { class: "num" }, "mean"),
          h("th", { class: "num" }, "max"),
        ),
      ),
      h(
        "tbody",
        {},
        row("motions, rotation", r.rotation_deg, true),
        row("motions, translation", r.translation, false),
        row("stops, rotation", r.pose_rotation_deg, true),
        row("stops, translation", r.pose_translation, false),
        r.linf !== null && r.linf !== undefined
          ? h(
              "tr",
              {},
              h("th", {}, "L∞ τ"),
              h("td", { class: "num" }, fmtLen(r.linf, unit)),
              h("td"),
              h("td"),
            )
          : null,
      ),
    ),
    h(
      "p",
      { class: "muted small" },
      "Motions: the residual of A·X = X·B. Stops: how far each stop's Y is from the mean Y.",
    ),
  );
}

// The coverage card's badge, from axisCoverage's level; "bad" is one axis, or none yet.
const COVERAGE_BADGE = { good: "good", ok: "fair", warn: "more axes needed" };
function coverageBadgeText(level, axisCount) {
  if (Object.hasOwn(COVERAGE_BADGE, level)) return COVERAGE_BADGE[level];
  return axisCount ? "one axis" : "no axes yet";
}

function coverageCard(s, model, f) {
  const cov = model.coverage;
  const c = cov ? axisCoverage(cov.axes, s.auto_solve.min_axis_angle_deg) : null;
  return card(
    "Motion coverage",
    {
      id: "coverage-card",
      extra: c
        ? h(
            "span",
            { class: `badge level-${c.level}`, "data-testid": "coverage-verdict" },
            coverageBadgeText(c.level, cov.axes.length),
          )
        : null,
    },
    h(
      "div",
      { class: "coverage" },
      h("canvas", {
        id: "coverage-canvas",
        width: 300,
        height: 300,
        "aria-label": "rotation axes of the motions",
      }),
      h(
        "div",
        { class: "coverage-text" },
        c ? h("p", { class: `verdict level-${c.level}` }, capitalise(c.verdict) + ".") : null,
        cov
          ? h(
              "p",
              {},
              `${cov.axes.length} motion axes shown (of ${cov.motionCount} motions; those ` +
                `rotating under ${s.auto_solve.min_rotation_deg}° have no axis).`,
            )
          : null,
        c && cov.axes.length
          ? h(
              "dl",
              { class: "facts compact" },
              h(
                "div",
                {},
                h("dt", {}, "widest separation"),
                h("dd", {}, `${fmt(c.widestDeg, 1)}°`),
              ),
              h(
                "div",
                {
                  title:
                    "eigenvalues of the axes' scatter matrix: 1/0/0 = one axis, ½/½/0 = one " +
                    "plane, ⅓ each = all directions alike",
                },
                h("dt", {}, "spread over 3 directions"),
                h(
                  "dd",
                  {},
                  `${c.eig.map((e) => fmt(e, 2)).join(" / ")}`,
                  h("span", { class: "muted small" }, "  (⅓ each is ideal)"),
                ),
              ),
            )
          : null,
        h(
          "p",
          { class: "muted small" },
          `Each dot is the rotation axis of one robot motion, in the ${f.axesFrame} frame, ` +
            "folded onto the upper half (an axis is a line) and drawn on Lambert's equal-area " +
            "projection: the centre is +z, the rim the x-y plane. Colour: rotation angle, " +
            "blue small to orange ≥ 90°. Empty regions are directions no motion rotates " +
            "about.",
        ),
      ),
    ),
  );
}

// Why the uncertainty card is empty: no calibration, or one without the refinement's covariance.
function noUncertaintyText(cal) {
  if (!cal) return "No calibration yet.";
  if (cal.refined) return "This refined solve carries no uncertainty estimate.";
  return (
    "This solve was not refined, so it carries no uncertainty estimate (it comes with the " +
    'maximum-likelihood refinement, "solver": {"refine": true}, where the daemon has it).'
  );
}

function uncertaintyCard(cal, unit) {
  const u = cal && cal.uncertainty;
  if (!u) {
    return card(
      "Uncertainty",
      { id: "uncertainty-card" },
      h("p", { class: "empty" }, noUncertaintyText(cal)),
    );
  }
  const tu = u.translation.unit || unit;
  return card(
    "Uncertainty",
    { id: "uncertainty-card", extra: h("span", { class: "muted" }, "one standard deviation") },
    h(
      "table",
      { class: "table stats", "data-testid": "uncertainty" },
      h(
        "thead",
        {},
        h(
          "tr",
          {},
          h("th", {}),
          ...["x", "y", "z", "total"].map((k) => h("th", { class: "num" }, k)),
        ),
      ),
      h(
        "tbody",
        {},
        h(
          "tr",
          {},
          h("th", {}, "rotation"),
          ...["x", "y", "z", "total"].map((k) =>
            h("td", { class: "num" }, fmtDeg(u.rotation_deg[k])),
          ),
        ),
        h(
          "tr",
          {},
          h("th", {}, "translation"),
          ...["x", "y", "z", "total"].map((k) =>
            h("td", { class: "num" }, fmtLen(u.translation[k], tu)),
          ),
        ),
      ),
    ),
    h(
      "p",
      { class: "muted small" },
      "From the refinement's covariance: the rotation about X's axes and each translation " +
        "component; total is the RMS size of the expected error.",
    ),
  );
}

// A stop's flag in the stops table (its row's class and its badge): "excluded" (left out of the
// solves), "outlier" (flagged by the latest solve), or "".
function stopFlag(pair, residual) {
  if (pair.excluded) return "excluded";
  return residual && residual.outlier ? "outlier" : "";
}
const FLAG_BADGE_LEVEL = { excluded: "level-muted", outlier: "level-bad" };

// The exclude/include button's label: "…" while its request runs.
function excludeButtonText(pair, busy) {
  if (busy) return "…";
  return pair.excluded ? "Include" : "Exclude";
}

// "12 stops in the latest solve, 2 flagged as outliers".
function residualSummary(stopCount, outlierCount) {
  const flagged = outlierCount ? `${outlierCount} flagged as outliers` : "none flagged";
  return `${stopCount} stops in the latest solve, ${flagged}`;
}

function residualCard(s, model, actions, unit) {
  const cal = model.calibration;
  const perPose = new Map(
    ((cal && cal.residuals && cal.residuals.per_pose) || []).map((p) => [p.index, p]),
  );
  const pairs = model.pairs || [];
  const bars = (key) =>
    pairs.map((p) => {
      const r = perPose.get(p.index);
      const raw = r ? r[key] : 0;
      const v = key === "translation" ? toMm(raw, unit) : raw;
      let what = "not in this solve";
      if (p.excluded) what = "excluded";
      else if (r) what = key === "rotation_deg" ? fmtDeg(raw) : fmtLen(raw, unit);
      const name = `stop ${p.index}${p.id ? ` (${p.id})` : ""}`;
      return {
        label: String(p.index),
        value: v,
        outlier: r && r.outlier,
        excluded: p.excluded,
        onClick: () => showStop(p.index),
        title: `${name}: ${what}${r && r.outlier ? " · outlier" : ""}`,
      };
    });
  const outliers = [...perPose.values()].filter((p) => p.outlier).length;
  const canWrite = true;
  const rows = pairs.map((p) => {
    const r = perPose.get(p.index);
    const busy = model.busy.pose === p.index;
    const flag = stopFlag(p, r);
    const toggleClass = p.excluded ? "include-btn" : "exclude-btn";
    return h(
      "tr",
      { "data-index": p.index, class: flag },
      h("td", { class: "num" }, p.index),
      h("td", { class: "mono" }, p.id ?? "—"),
      h("td", { class: "num" }, r ? fmtDeg(r.rotation_deg) : "—"),
      h("td", { class: "num" }, r ? fmtLen(r.translation, unit) : "—"),
      h("td", {}, flag ? h("span", { class: `badge ${FLAG_BADGE_LEVEL[flag]}` }, flag) : ""),
      h("td", {}, timeEl(p.received_at)),
      h(
        "td",
        { class: "copy-cell" },
        h(
          "button",
          {
            type: "button",
            class: `btn btn-small ${toggleClass} ${flag === "outlier" ? "btn-danger" : ""}`,
            disabled: busy || !canWrite,
            onclick: () => actions.setExcluded(p.index, !p.excluded),
            title: p.excluded
              ? "Bring this stop back into the solves"
              : "Leave this stop out of the solves (needs a write token); the session re-solves",
          },
          excludeButtonText(p, busy),
        ),
      ),
    );
  });
  return card(
    "Per-stop residuals",
    {
      id: "residual-card",
      extra: h("span", { class: "muted" }, cal ? residualSummary(perPose.size, outliers) : ""),
    },
    cal
      ? h(
          "div",
          { class: "grid two charts" },
          barChart(bars("rotation_deg"), { title: "Rotation per stop", unit: "deg" }),
          barChart(bars("translation"), { title: "Translation per stop", unit: "mm" }),
        )
      : h("p", { class: "empty" }, "Residuals appear after the first solve."),
    cal &&
      h(
        "p",
        { class: "legend-row small" },
        h("span", { class: "key bar" }),
        "stop",
        h("span", { class: "key outlier" }, ""),
        "outlier (a candidate to exclude)",
        h("span", { class: "key excluded" }),
        "excluded",
      ),
    h(
      "div",
      { class: "table-wrap stops-wrap", "data-keep-scroll": "stops" },
      h(
        "table",
        { class: "table stops", "data-testid": "stops" },
        h(
          "thead",
          {},
          h(
            "tr",
            {},
            h("th", { class: "num" }, "#"),
            h("th", {}, "id"),
            h("th", { class: "num" }, "rotation"),
            h("th", { class: "num" }, "translation"),
            h("th", {}, "flag"),
            h("th", {}, "received"),
            h("th", {}),
          ),
        ),
        h("tbody", {}, rows),
      ),
    ),
  );
}

// Scrolls the stops table to a stop and highlights it for a moment (a click on its bar).
function showStop(index) {
  const row = document.querySelector(`[data-testid=stops] tr[data-index="${index}"]`);
  if (!row) return;
  const wrap = row.closest(".table-wrap");
  wrap.scrollTop = row.offsetTop - wrap.clientHeight / 2;
  row.classList.add("flash");
  setTimeout(() => row.classList.remove("flash"), 1600);
}

function historyCard(model, unit) {
  const solves = (model.solves || []).filter((x) => x.X);
  const latest = solves[0];
  const rot = [];
  const trans = [];
  const dRot = [];
  const dTrans = [];
  for (const sv of solves) {
    if (sv.residuals && sv.residuals.rotation_deg)
      rot.push([sv.number, sv.residuals.rotation_deg.rms]);
    if (sv.residuals && sv.residuals.translation) {
      trans.push([sv.number, toMm(sv.residuals.translation.rms, unit)]);
    }
    const d = transformDistance(sv.X.matrix, latest.X.matrix);
    dRot.push([sv.number, d.rotationDeg]);
    dTrans.push([sv.number, toMm(d.translation, unit)]);
  }
  const table = h(
    "table",
    { class: "table history", "data-testid": "history" },
    h(
      "thead",
      {},
      h(
        "tr",
        {},
        ...[
          "#",
          "when",
          "trigger",
          "method",
          "stops",
          "RMS rotation",
          "RMS translation",
          "ΔR from latest",
          "Δt from latest",
        ].map((t, k) => h("th", { class: k >= 4 ? "num" : "" }, t)),
      ),
    ),
    h(
      "tbody",
      {},
      (model.solves || []).slice(0, 50).map((sv) => {
        const d = sv.X && latest ? transformDistance(sv.X.matrix, latest.X.matrix) : null;
        return h(
          "tr",
          {},
          h("td", { class: "num" }, sv.number),
          h("td", {}, timeEl(sv.created_at)),
          h("td", {}, sv.trigger),
          h("td", {}, solveMethodText(sv)),
          h("td", { class: "num" }, sv.pose_count ?? "—"),
          h("td", { class: "num" }, sv.residuals ? fmtDeg(sv.residuals.rotation_deg?.rms) : "—"),
          h(
            "td",
            { class: "num" },
            sv.residuals ? fmtLen(sv.residuals.translation?.rms, unit) : "—",
          ),
          h("td", { class: "num" }, d ? fmtDeg(d.rotationDeg) : "—"),
          h("td", { class: "num" }, d ? fmtLen(d.translation, unit) : "—"),
        );
      }),
    ),
  );
  return card(
    "Solve history",
    {
      id: "history-card",
      extra: h("span", { class: "muted" }, `${(model.solves || []).length} solves`),
    },
    historyCharts(solves.length, rot, trans, dRot, dTrans),
    solves.length
      ? h("div", { class: "table-wrap history-wrap", "data-keep-scroll": "history" }, table)
      : null,
  );
}

// The history's charts need two solves to draw a line: with none or one, a sentence says so.
function historyCharts(count, rot, trans, dRot, dTrans) {
  if (count === 0) return h("p", { class: "empty" }, "No solves yet.");
  if (count === 1) {
    return h(
      "p",
      { class: "empty", "data-testid": "history-single" },
      "One solve so far: the charts of the residuals and of X's change appear from the second.",
    );
  }
  const chart = (name, cls, points, title) =>
    lineChart([{ name, cls, points }], { title, xLabel: "solve #", minSpan: 0.01 });
  return h(
    "div",
    { class: "grid two charts" },
    chart("rotation", "s1", rot, "Residual RMS, rotation (deg)"),
    chart("translation", "s2", trans, "Residual RMS, translation (mm)"),
    chart("ΔR", "s3", dRot, "X's rotation vs latest (deg)"),
    chart("Δt", "s4", dTrans, "X's translation vs latest (mm)"),
  );
}

// Rows for the method comparison: the latest solve of each method in the history, the stages of
// the latest calibration (e.g. "refined"), and what a "compare methods" run returned.
const ROW_ORDER = [
  "IDQ (L2)",
  "IDQ (L∞)",
  "CDQ (Daniilidis)",
  "Tsai–Lenz",
  "Park–Martin",
  "Refined (ML)",
];
// "IDQ (L2)", "IDQ (L∞)", "Tsai–Lenz": IDQ with each translation norm is a row of its own.
const methodLabel = (method, norm) =>
  method === "idq" ? `${methodName(method)} (${normName(norm)})` : methodName(method);

function comparisonRows(model) {
  const rows = new Map();
  const add = (label, row) => {
    if (!rows.has(label)) rows.set(label, { label, ...row });
  };
  // Each stage of a calibration document ("idq", "cdq", ..., "refined") is one estimate.
  const stages = (doc, source) => {
    for (const [name, est] of Object.entries((doc && doc.estimates) || {})) {
      const label = name === "refined" ? "Refined (ML)" : methodLabel(name, doc.translation_norm);
      add(label, { source, stops: doc.pose_count, X: est.X, residuals: est.residuals });
    }
  };
  const latest = model.session.latest_solve;
  stages(model.calibration, `latest calibration${latest ? ` (#${latest.number})` : ""}`);
  for (const doc of model.compare.docs || []) stages(doc, "compare run");
  for (const sv of model.solves || []) {
    // newest first: the latest solve of each method
    if (sv.X)
      add(methodLabel(sv.method, sv.translation_norm), {
        source: `solve #${sv.number}`,
        stops: sv.pose_count,
        X: sv.X,
        residuals: sv.residuals,
      });
  }
  const rank = (l) => (ROW_ORDER.indexOf(l) < 0 ? 99 : ROW_ORDER.indexOf(l));
  return [...rows.values()].sort((a, b) => rank(a.label) - rank(b.label));
}

function compareCard(s, model, actions, unit) {
  const reference = model.calibration && model.calibration.X;
  const rows = comparisonRows(model);
  const c = model.compare;
  return card(
    "Methods compared",
    {
      id: "compare-card",
      extra: h(
        "button",
        {
          type: "button",
          class: "btn",
          onclick: () => actions.compareMethods(),
          disabled: c.running || !s.readiness.ready,
          "data-testid": "compare",
        },
        c.running ? `Running ${c.progress}…` : "Compare methods",
      ),
    },
    h(
      "p",
      { class: "muted small" },
      "The stages of the latest calibration (the method's own estimate, and the refined one " +
        "when the session refines), what a comparison run on this page returned, and the " +
        "latest solve of each other method in the history, each against the X shown. ",
      h("strong", {}, "Compare methods"),
      " solves the current stops, unrefined, with CDQ, Tsai–Lenz, Park–Martin and IDQ with " +
        "both translation norms (and a refined IDQ when the session does not refine) through ",
      h("code", {}, "POST …/solve"),
      ": each run is recorded in the solve history (trigger manual), and a last solve with " +
        "the session's own settings keeps the latest calibration the session's method. It " +
        "needs a write token.",
    ),
    c.error ? h("p", { class: "action-msg level-bad" }, c.error) : null,
    rows.length === 0
      ? h("p", { class: "empty" }, "No solves yet.")
      : h(
          "div",
          { class: "table-wrap" },
          h(
            "table",
            { class: "table compare", "data-testid": "compare-table" },
            h(
              "thead",
              {},
              h(
                "tr",
                {},
                ...[
                  "Method",
                  "Source",
                  "stops",
                  "translation",
                  "ΔR from X shown",
                  "Δt from X shown",
                  "RMS rotation",
                  "RMS translation",
                ].map((t, k) => h("th", { class: k >= 2 && k !== 3 ? "num" : "" }, t)),
              ),
            ),
            h(
              "tbody",
              {},
              rows.map((r) => {
                const d = reference ? transformDistance(r.X.matrix, reference.matrix) : null;
                const t = r.X.translation;
                return h(
                  "tr",
                  {},
                  h("th", {}, r.label),
                  h("td", { class: "muted" }, r.source),
                  h("td", { class: "num" }, r.stops ?? "—"),
                  h(
                    "td",
                    { class: "mono" },
                    `[${t.map((v) => fmt(toMm(v, unit), 2)).join(", ")}] mm`,
                  ),
                  h("td", { class: "num" }, d ? fmtDeg(d.rotationDeg) : "—"),
                  h("td", { class: "num" }, d ? fmtLen(d.translation, unit) : "—"),
                  h(
                    "td",
                    { class: "num" },
                    r.residuals && r.residuals.rotation_deg
                      ? fmtDeg(r.residuals.rotation_deg.rms)
                      : "—",
                  ),
                  h(
                    "td",
                    { class: "num" },
                    r.residuals && r.residuals.translation
                      ? fmtLen(r.residuals.translation.rms, unit)
                      : "—",
                  ),
                );
              }),
            ),
          ),
        ),
  );
}

// The coverage of the current (non-excluded) stops, from the canonical robot poses.
export function computeCoverage(session, pairs) {
  const robots = (pairs || []).filter((p) => !p.excluded).map((p) => p.canonical.robot.matrix);
  return motionAxes(
    robots,
    session.configuration,
    session.pairing,
    session.auto_solve.min_rotation_deg,
  );
}

export { quaternionOf, rotationOf, rotationVectorOf, translationOf };
