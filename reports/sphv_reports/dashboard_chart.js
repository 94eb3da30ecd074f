// Inline SVG line charts for reports/dashboard.html (no network, no library).
// The page embeds its data as JSON in <script id="dashboard-data">; this script
// draws every <div class="chart" data-chart="KEY"> from data.charts[KEY] and
// then marks #render-status data-state="ok" (the headless-browser test reads it).
"use strict";
(function () {
  const SVG = "http://www.w3.org/2000/svg";
  const W = 620, H = 360, M = { l: 92, r: 190, t: 34, b: 56 };
  const SUPERSCRIPT = { "-": "⁻", "0": "⁰", "1": "¹", "2": "²", "3": "³", "4": "⁴", "5": "⁵",
                        "6": "⁶", "7": "⁷", "8": "⁸", "9": "⁹" };
  const COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                  "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
  const status = document.getElementById("render-status");
  window.addEventListener("error", function (e) {
    status.dataset.state = "error";
    status.textContent = "chart error: " + e.message;
  });

  function el(name, attrs, parent, text) {
    const e = document.createElementNS(SVG, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  function fmt(v) {
    if (v === 0) return "0";
    const a = Math.abs(v);
    if (a >= 1e4 || a < 1e-2) {
      const e = Math.floor(Math.log10(a)), m = v / Math.pow(10, e);
      const power = "10" + String(e).split("").map(c => SUPERSCRIPT[c]).join("");
      return (Math.abs(m - 1) < 1e-9 ? "" : (+m.toFixed(1)) + "·") + power;
    }
    return String(+v.toPrecision(3));
  }

  // Ticks for a log axis: decades, with 2 and 5 when the range is narrow.
  function logTicks(lo, hi) {
    const ticks = [];
    const steps = (Math.log10(hi) - Math.log10(lo) < 2.5) ? [1, 2, 5] : [1];
    for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++)
      for (const s of steps) { const v = s * Math.pow(10, e); if (v >= lo * 0.999 && v <= hi * 1.001) ticks.push(v); }
    // Less than a decade and a half: linear ticks read better than one or two decade marks.
    return ticks.length >= 3 ? ticks : linTicks(lo, hi).filter(v => v > 0);
  }

  function linTicks(lo, hi) {
    const span = hi - lo || 1, step0 = Math.pow(10, Math.floor(Math.log10(span / 5)));
    const step = [1, 2, 5, 10].map(s => s * step0).find(s => span / s <= 6);
    const ticks = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-12; v += step) ticks.push(+v.toPrecision(12));
    return ticks;
  }

  function axis(lo, hi, log, a, b) {
    if (log) { lo = Math.log10(lo); hi = Math.log10(hi); }
    if (hi - lo < 1e-12) { lo -= 0.5; hi += 0.5; }
    const pad = 0.05 * (hi - lo); lo -= pad; hi += pad;
    const f = v => a + (b - a) * ((log ? Math.log10(v) : v) - lo) / (hi - lo);
    f.lo = log ? Math.pow(10, lo) : lo; f.hi = log ? Math.pow(10, hi) : hi;
    return f;
  }

  function draw(div, spec) {
    const pts = [].concat(...spec.series.map(s => s.points));
    const xs = pts.map(p => p[0]).filter(v => !spec.xlog || v > 0);
    const ys = pts.map(p => p[1]).filter(v => !spec.ylog || v > 0).concat(spec.hline !== undefined ? [spec.hline] : []);
    if (!xs.length || !ys.length) { div.textContent = "no data"; return; }
    const X = axis(Math.min(...xs), Math.max(...xs), spec.xlog, M.l, W - M.r);
    const Y = axis(Math.min(...ys), Math.max(...ys), spec.ylog, H - M.b, M.t);
    const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, width: W, height: H, role: "img",
                            "aria-label": spec.title, class: "chart-svg" }, div);
    el("text", { x: M.l, y: 20, "font-size": 15, "font-weight": "bold" }, svg, spec.title);
    const xt = spec.xticks ? spec.xticks.map(t => t[0]) : (spec.xlog ? logTicks(X.lo, X.hi) : linTicks(X.lo, X.hi));
    const yt = spec.ylog ? logTicks(Y.lo, Y.hi) : linTicks(Y.lo, Y.hi);
    for (const t of xt) {
      el("line", { x1: X(t), x2: X(t), y1: M.t, y2: H - M.b, stroke: "#e3e3e3" }, svg);
      const label = spec.xticks ? spec.xticks.find(k => k[0] === t)[1] : fmt(t);
      el("text", { x: X(t), y: H - M.b + 18, "text-anchor": "middle", "font-size": 12 }, svg, label);
    }
    for (const t of yt) {
      el("line", { x1: M.l, x2: W - M.r, y1: Y(t), y2: Y(t), stroke: "#e3e3e3" }, svg);
      el("text", { x: M.l - 6, y: Y(t) + 4, "text-anchor": "end", "font-size": 12 }, svg, fmt(t));
    }
    el("rect", { x: M.l, y: M.t, width: W - M.r - M.l, height: H - M.b - M.t, fill: "none", stroke: "#555" }, svg);
    el("text", { x: (M.l + W - M.r) / 2, y: H - 12, "text-anchor": "middle", "font-size": 13 }, svg, spec.xlabel);
    el("text", { x: 14, y: (M.t + H - M.b) / 2, "text-anchor": "middle", "font-size": 13,
                 transform: `rotate(-90 14 ${(M.t + H - M.b) / 2})` }, svg, spec.ylabel);
    if (spec.hline !== undefined)
      el("line", { x1: M.l, x2: W - M.r, y1: Y(spec.hline), y2: Y(spec.hline), stroke: "#444",
                   "stroke-dasharray": "5 4" }, svg);
    spec.series.forEach((s, i) => {
      const color = COLORS[i % COLORS.length];
      const p = s.points.filter(q => (!spec.xlog || q[0] > 0) && (!spec.ylog || q[1] > 0));
      el("polyline", { points: p.map(q => `${X(q[0])},${Y(q[1])}`).join(" "), fill: "none",
                       stroke: color, "stroke-width": 2 }, svg);
      for (const q of p) {
        const c = el("circle", { cx: X(q[0]), cy: Y(q[1]), r: 3.5, fill: color }, svg);
        el("title", {}, c, `${s.name}: ${q[2] !== undefined ? q[2] : fmt(q[0])} → ${fmt(q[1])}`);
      }
      const ly = M.t + 8 + 18 * i;
      if (ly < H - 10) {
        el("line", { x1: W - M.r + 12, x2: W - M.r + 32, y1: ly, y2: ly, stroke: color, "stroke-width": 3 }, svg);
        const name = s.name.length > 24 ? s.name.slice(0, 23) + "…" : s.name;
        el("title", {}, el("text", { x: W - M.r + 37, y: ly + 4, "font-size": 12 }, svg, name), s.name);
      }
    });
  }

  const data = JSON.parse(document.getElementById("dashboard-data").textContent);
  let drawn = 0;
  for (const div of document.querySelectorAll("div.chart")) {
    draw(div, data.charts[div.dataset.chart]);
    drawn++;
  }
  if (status.dataset.state !== "error") {
    status.dataset.state = "ok";
    status.dataset.charts = String(drawn);
    status.textContent = `${drawn} charts drawn`;
  }
})();
