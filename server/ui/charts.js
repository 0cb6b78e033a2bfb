// Hand-written charts: SVG bar and line charts, and a canvas plot of rotation axes on an
// equal-area projection of the sphere. Colours come from style.css classes.

const NS = "http://www.w3.org/2000/svg";

export function svg(tag, attrs = {}, text) {
  const el = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, String(v));
  if (text !== undefined) el.textContent = text;
  return el;
}

// About `count` round tick values covering [lo, hi].
export function niceTicks(lo, hi, count = 4) {
  if (!(hi > lo)) hi = lo + 1;
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || 10 * mag;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step)
    ticks.push(+v.toPrecision(12));
  return ticks;
}

export function formatTick(v) {
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1000 || a < 0.001) return v.toExponential(1);
  return String(+v.toPrecision(3));
}

// A bar's class: an excluded stop is grey, an outlier red, any other the plain colour.
function barClass(item) {
  if (item.excluded) return "bar excluded";
  return item.outlier ? "bar outlier" : "bar";
}

// Vertical bars, one per item {label, value, outlier, excluded, title}; `onClick(item)` optional.
export function barChart(items, { width = 640, height = 150, unit = "", title = "" } = {}) {
  const m = { l: 52, r: 10, t: 22, b: 22 };
  const root = svg("svg", {
    viewBox: `0 0 ${width} ${height}`,
    class: "chart bar-chart",
    role: "img",
    "aria-label": title,
  });
  const w = width - m.l - m.r;
  const h = height - m.t - m.b;
  const max = Math.max(1e-12, ...items.map((d) => d.value || 0));
  const ticks = niceTicks(0, max, 3);
  const top = Math.max(max, ticks[ticks.length - 1]);
  const y = (v) => m.t + h - (v / top) * h;
  root.append(
    svg("text", { x: m.l, y: 14, class: "chart-title" }, `${title}${unit ? ` (${unit})` : ""}`),
  );
  for (const t of ticks) {
    root.append(svg("line", { x1: m.l, x2: m.l + w, y1: y(t), y2: y(t), class: "grid" }));
    root.append(
      svg("text", { x: m.l - 6, y: y(t) + 4, class: "tick", "text-anchor": "end" }, formatTick(t)),
    );
  }
  const slot = w / Math.max(1, items.length);
  const bw = Math.max(1, Math.min(18, slot * 0.75));
  items.forEach((d, k) => {
    const x = m.l + k * slot + (slot - bw) / 2;
    // An excluded stop has no residual: a short grey stub marks its place.
    const v = d.value || 0;
    const cls = barClass(d);
    const barH = d.excluded ? 4 : Math.max(0.5, m.t + h - y(v));
    const rect = svg("rect", { x, y: m.t + h - barH, width: bw, height: barH, class: cls });
    rect.append(svg("title", {}, d.title || `${d.label}: ${v}`));
    if (d.onClick) {
      rect.addEventListener("click", () => d.onClick(d));
      rect.classList.add("clickable");
    }
    root.append(rect);
  });
  // A few x labels (stop indices), not crowding each other.
  const every = Math.ceil(items.length / Math.max(1, Math.floor(w / 28)));
  items.forEach((d, k) => {
    if (k % every !== 0) return;
    root.append(
      svg(
        "text",
        { x: m.l + k * slot + slot / 2, y: height - 6, class: "tick", "text-anchor": "middle" },
        d.label,
      ),
    );
  });
  root.append(svg("line", { x1: m.l, x2: m.l + w, y1: m.t + h, y2: m.t + h, class: "axis" }));
  return root;
}

// Lines over a shared x: series [{name, cls, points: [[x, y], ...]}]. Points are drawn as dots
// too, so that a history of one or two solves still shows.
export function lineChart(
  series,
  {
    width = 560,
    height = 170,
    title = "",
    xLabel = "",
    yLabel = "",
    minSpan = 1e-12,
    dots = true,
  } = {},
) {
  const m = { l: 52, r: 12, t: 30, b: 34 };
  const root = svg("svg", {
    viewBox: `0 0 ${width} ${height}`,
    class: "chart line-chart",
    role: "img",
    "aria-label": title,
  });
  const w = width - m.l - m.r;
  const h = height - m.t - m.b;
  const all = series.flatMap((s) => s.points);
  root.append(svg("text", { x: m.l, y: 15, class: "chart-title" }, title));
  if (all.length === 0) {
    root.append(
      svg(
        "text",
        { x: m.l + w / 2, y: m.t + h / 2, class: "empty", "text-anchor": "middle" },
        "no data yet",
      ),
    );
    return root;
  }
  let xmin = Math.min(...all.map((p) => p[0]));
  let xmax = Math.max(...all.map((p) => p[0]));
  if (xmax === xmin) {
    xmin -= 1;
    xmax += 1;
  }
  const ymaxData = Math.max(minSpan, ...all.map((p) => p[1]));
  const yt = niceTicks(0, ymaxData, 4);
  const ymax = Math.max(ymaxData, yt[yt.length - 1]);
  const X = (v) => m.l + ((v - xmin) / (xmax - xmin)) * w;
  const Y = (v) => m.t + h - (v / ymax) * h;
  for (const t of yt) {
    root.append(svg("line", { x1: m.l, x2: m.l + w, y1: Y(t), y2: Y(t), class: "grid" }));
    root.append(
      svg("text", { x: m.l - 6, y: Y(t) + 4, class: "tick", "text-anchor": "end" }, formatTick(t)),
    );
  }
  for (const t of niceTicks(xmin, xmax, 6).filter((v) => Number.isInteger(v) && v >= 1)) {
    root.append(
      svg("text", { x: X(t), y: m.t + h + 14, class: "tick", "text-anchor": "middle" }, String(t)),
    );
  }
  root.append(svg("line", { x1: m.l, x2: m.l + w, y1: m.t + h, y2: m.t + h, class: "axis" }));
  if (xLabel)
    root.append(
      svg(
        "text",
        { x: m.l + w / 2, y: height - 4, class: "axis-label", "text-anchor": "middle" },
        xLabel,
      ),
    );
  if (yLabel)
    root.append(
      svg(
        "text",
        {
          x: 12,
          y: m.t + h / 2,
          class: "axis-label",
          "text-anchor": "middle",
          transform: `rotate(-90 12 ${m.t + h / 2})`,
        },
        yLabel,
      ),
    );
  let lx = m.l + w;
  for (const s of series.length > 1 ? [...series].reverse() : []) {
    const label = svg(
      "text",
      { x: lx, y: 15, class: `legend ${s.cls}`, "text-anchor": "end" },
      `● ${s.name}`,
    );
    root.append(label);
    lx -= 14 + 7 * s.name.length;
  }
  for (const s of series) {
    const pts = [...s.points].sort((a, b) => a[0] - b[0]);
    if (pts.length > 1) {
      root.append(
        svg("polyline", {
          points: pts.map((p) => `${X(p[0]).toFixed(1)},${Y(p[1]).toFixed(1)}`).join(" "),
          class: `line ${s.cls}`,
        }),
      );
    }
    for (const p of dots ? pts : []) {
      const dot = svg("circle", { cx: X(p[0]), cy: Y(p[1]), r: 2.6, class: `dot ${s.cls}` });
      dot.append(svg("title", {}, `${s.name} #${p[0]}: ${formatTick(p[1])}`));
      root.append(dot);
    }
  }
  return root;
}

// How opaque each dot is: fainter as there are more, so that dense regions still show density.
function dotAlpha(count) {
  if (count > 3000) return 0.25;
  return count > 500 ? 0.45 : 0.8;
}

// Rotation axes (unit vectors, signs folded so that z >= 0: an axis is a line) on Lambert's
// azimuthal equal-area projection of the upper hemisphere: equal areas of directions get equal
// areas of the disc, so a bare region is a direction no motion rotates about. Colour: the
// motion's rotation angle.
export function drawAxisSphere(canvas, axes, { frame = "flange" } = {}) {
  const dpr = window.devicePixelRatio || 1;
  const size = canvas.clientWidth || 300;
  canvas.width = size * dpr;
  canvas.height = size * dpr;
  const g = canvas.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, size, size);
  const c = size / 2;
  const R = size / 2 - 22;
  const css = getComputedStyle(canvas);
  const ink = css.getPropertyValue("--muted").trim() || "#667";
  const grid = css.getPropertyValue("--grid").trim() || "#dde";
  g.fillStyle = css.getPropertyValue("--panel-2").trim() || "#f6f7f9";
  g.beginPath();
  g.arc(c, c, R, 0, 2 * Math.PI);
  g.fill();
  g.strokeStyle = grid;
  g.lineWidth = 1;
  // Circles of polar angle 30°, 60°, 90° (the rim): r = √2 sin(θ/2) / √2 · R.
  for (const theta of [30, 60, 90]) {
    const r = ((Math.SQRT2 * Math.sin((theta * Math.PI) / 360)) / Math.SQRT2) * R;
    g.beginPath();
    g.arc(c, c, r, 0, 2 * Math.PI);
    g.stroke();
  }
  for (let k = 0; k < 4; k++) {
    const a = (k * Math.PI) / 4;
    g.beginPath();
    g.moveTo(c - R * Math.cos(a), c - R * Math.sin(a));
    g.lineTo(c + R * Math.cos(a), c + R * Math.sin(a));
    g.stroke();
  }
  g.fillStyle = ink;
  g.font = "11px system-ui, sans-serif";
  g.textAlign = "center";
  g.fillText("+x", c + R + 11, c + 4);
  g.fillText("−x", c - R - 11, c + 4);
  g.fillText("+y", c, c - R - 8);
  g.fillText("−y", c, c + R + 16);
  g.fillText(`+z (${frame})`, c + 26, c - 5);
  const alpha = dotAlpha(axes.length);
  const dot = axes.length > 3000 ? 1.6 : 2.4;
  for (const { axis, angleDeg } of axes) {
    let [x, y, z] = axis;
    if (z < 0) {
      x = -x;
      y = -y;
      z = -z;
    }
    const k = Math.sqrt(2 / (1 + z)) / Math.SQRT2;
    const px = c + x * k * R;
    const py = c - y * k * R;
    const t = Math.min(1, angleDeg / 90);
    g.fillStyle = `hsla(${210 - 170 * t}, 75%, ${48 - 8 * t}%, ${alpha})`;
    g.beginPath();
    g.arc(px, py, dot, 0, 2 * Math.PI);
    g.fill();
  }
}
