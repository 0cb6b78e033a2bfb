// Stream sessions in the session view (issue 16): the clock offset between the robot's and the
// camera's streams, the samples the solve used, and both streams' angular speeds on the robot
// clock. With the offset right the two curves lie on each other; a visible shift is a wrong one.

import { get, sessionPath } from "./api.js";
import { lineChart } from "./charts.js";
import { fmt, h } from "./views.js";

// Fetched with the session whenever its revision changes; null for a session that takes pairs.
export async function loadStreams(session) {
  if (session.pairing !== "stream") return null;
  return get(`${sessionPath(session.id)}/streams`)
    .then((r) => r.body)
    .catch((e) => ({ error: e.message }));
}

function offsetText(offset) {
  if (!offset) return "not solved yet";
  const ms = offset.seconds * 1000;
  if (!offset.estimated) return `${fmt(ms, 1)} ms (fixed by the session)`;
  return `${fmt(ms, 1)} ms ± ${fmt(offset.sd * 1000, 1)} ms (estimated)`;
}

function rateText(summary) {
  if (!summary || !summary.samples) return "no samples";
  const rate = summary.rate_hz === null ? "" : `, ${fmt(summary.rate_hz, 1)} Hz`;
  return `${summary.samples} samples${rate}`;
}

function row(label, text, testid) {
  return h("tr", {}, h("th", {}, label), h("td", { "data-testid": testid }, text));
}

export function streamCard(streams, calibration) {
  const head = h("div", { class: "card-head" }, h("h2", {}, "Streams"));
  if (!streams || streams.error) {
    const why = streams ? streams.error : "loading";
    return h(
      "section",
      { class: "card", id: "stream-card" },
      head,
      h("p", { class: "empty" }, why),
    );
  }
  const used = calibration && calibration.stream ? String(calibration.stream.used) : "—";
  const curves = streams.angular_speed;
  return h(
    "section",
    { class: "card", id: "stream-card" },
    head,
    h(
      "table",
      { class: "kv" },
      row("Clock offset δ (robot = camera + δ)", offsetText(streams.time_offset), "stream-offset"),
      row("Robot stream", rateText(streams.robot), "stream-robot"),
      row("Camera stream", rateText(streams.camera), "stream-camera"),
      row("Camera samples used", used, "stream-used"),
    ),
    lineChart(
      [
        { name: "robot", cls: "s1", points: curves.robot },
        { name: "camera, shifted by δ", cls: "s2", points: curves.camera },
      ],
      {
        width: 1100,
        height: 220,
        title: "Angular speed on the robot clock",
        xLabel: "s since the first robot sample",
        yLabel: "rad/s",
        dots: false,
      },
    ),
  );
}
