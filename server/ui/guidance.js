// Guided calibration in the session view (issue 15): the suggested next stops (in the session's
// robot format, with copy buttons, and the uncertainty each is predicted to leave), progress
// toward the session's target, the drift state and the verification history.

import { get, getAll, sessionPath } from "./api.js";
import { copyButton, fmt, fmtDeg, fmtLen, h, timeEl } from "./views.js";

// Fetched with the session whenever its revision changes.
export async function loadGuidance(session) {
  const path = sessionPath(session.id);
  const [suggestions, verifications] = await Promise.all([
    session.pose_count > 0
      ? get(`${path}/suggestions`)
          .then((r) => r.body)
          .catch((e) => ({ error: e.message }))
      : Promise.resolve({ error: "no stops yet: the default plan starts from the first stop" }),
    getAll(`${path}/verifications`, "verifications", 200).catch(() => []),
  ]);
  return { suggestions, verifications };
}

const DRIFT_TEXT = {
  none: "No drift: the verifications agree with X.",
  suspected: "Drift suspected: one verification disagrees with X. Verify again.",
  drifted: "Drifted: two verifications in a row disagree with X. Recalibrate the camera.",
};

function robotText(robot, format) {
  if (format && Array.isArray(robot[format])) return robot[format].map((v) => fmt(v, 4)).join(", ");
  return JSON.stringify(robot.matrix);
}

function sigmaText(u) {
  if (!u) return "—";
  return `${fmtDeg(u.rotation_deg.total)} / ${fmtLen(u.translation.total, u.translation.unit)}`;
}

// The worse of the two ratios target/current as a fraction reached (1: converged).
function progressFraction(current, target) {
  if (!current || !target) return null;
  const r = target.rotation_deg / current.rotation_deg.total;
  const t = target.translation / current.translation.total;
  return Math.max(0, Math.min(1, r, t));
}

function progressBlock(s, suggestions) {
  if (!s.target)
    return h(
      "p",
      { class: "muted" },
      "No accuracy target set (session setting target: {rotation_deg, translation}).",
    );
  const current = suggestions && suggestions.current_uncertainty;
  const fraction = progressFraction(current, s.target);
  const text = s.converged ? s.state_reason : (s.readiness && s.readiness.reason) || "";
  return h(
    "div",
    { class: "guidance-progress", "data-testid": "target-progress" },
    h(
      "p",
      {},
      `Target (1σ): ${fmtDeg(s.target.rotation_deg)} / ` +
        `${fmtLen(s.target.translation, s.units.length)}; now ${sigmaText(current)}.`,
    ),
    fraction === null
      ? null
      : h("progress", {
          max: "1",
          value: String(fraction),
          "aria-label": "progress to the target",
        }),
    text ? h("p", { class: s.converged ? "good" : "muted" }, text) : null,
  );
}

function suggestionsBlock(s, suggestions) {
  if (!suggestions || suggestions.error)
    return h("p", { class: "empty" }, `No suggestions: ${suggestions ? suggestions.error : "—"}.`);
  if (suggestions.converged)
    return h("p", { class: "good" }, "Target reached: no more stops needed.");
  const format = s.robot_format;
  const rows = suggestions.suggestions.map((sg, k) => {
    const text = robotText(sg.robot, format);
    return h(
      "tr",
      {},
      h("td", { class: "num" }, String(k + 1)),
      h("td", { class: "mono" }, text),
      h("td", {}, sigmaText(sg.predicted_uncertainty)),
      h("td", { class: "copy-cell" }, copyButton(text)),
    );
  });
  return h(
    "div",
    {},
    h(
      "p",
      { class: "muted" },
      suggestions.plan === "default"
        ? "Default plan around the first stop (no solve yet): rotations of 20–40° about two " +
            "and three axes."
        : "Best first, ranked by the uncertainty of X predicted after the stop.",
    ),
    h(
      "table",
      { class: "table", "data-testid": "suggestions" },
      h(
        "thead",
        {},
        h(
          "tr",
          {},
          h("th", {}, "#"),
          h("th", {}, `Robot pose (${format || "matrix"})`),
          h("th", {}, "Predicted 1σ after"),
          h("th", {}, ""),
        ),
      ),
      h("tbody", {}, rows),
    ),
  );
}

function verificationsBlock(s, verifications) {
  const drift = s.drift || { state: "none", since: null };
  const head = h(
    "p",
    { class: `drift drift-${drift.state}`, "data-testid": "drift" },
    DRIFT_TEXT[drift.state] || drift.state,
    drift.since ? [" Since ", timeEl(drift.since), "."] : null,
  );
  if (!verifications.length)
    return h(
      "div",
      {},
      head,
      h(
        "p",
        { class: "muted" },
        "No verifications yet (POST .../verifications with a pose pair after a solve).",
      ),
    );
  const rows = verifications
    .slice(-20)
    .reverse()
    .map((v) =>
      h(
        "tr",
        {},
        h("td", { class: "num" }, String(v.index)),
        h("td", {}, timeEl(v.created_at)),
        h("td", { class: v.verdict === "drifted" ? "bad" : "good" }, v.verdict),
        h("td", { class: "num" }, fmtDeg(v.rotation_deg)),
        h("td", { class: "num" }, fmtLen(v.translation, v.unit)),
        h("td", { class: "num" }, fmt(v.p_value, 4)),
      ),
    );
  return h(
    "div",
    {},
    head,
    h(
      "table",
      { class: "table", "data-testid": "verifications" },
      h(
        "thead",
        {},
        h(
          "tr",
          {},
          h("th", {}, "#"),
          h("th", {}, "When"),
          h("th", {}, "Verdict"),
          h("th", {}, "Rotation"),
          h("th", {}, "Translation"),
          h("th", {}, "p"),
        ),
      ),
      h("tbody", {}, rows),
    ),
  );
}

export function guidanceCard(s, guidance) {
  const g = guidance || { suggestions: null, verifications: [] };
  return h(
    "section",
    { class: "card", id: "guidance-card" },
    h("div", { class: "card-head" }, h("h2", {}, "Guided calibration")),
    progressBlock(s, g.suggestions),
    h("h3", {}, "Next stops"),
    suggestionsBlock(s, g.suggestions),
    h("h3", {}, "Verification and drift"),
    verificationsBlock(s, g.verifications),
  );
}
