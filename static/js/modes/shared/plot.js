// Plots as inline SVG, no library: a scrolling time plot for the simulation (last ~10 s) and a
// log-scale plot for the comparison page. Drawn in CSS pixels (viewBox = the element's size), so
// text never scales with the card.
//
// Test hooks: the <svg> carries data-points (samples kept in the window) and each series' path
// data-series="<key>" with data-count (points drawn) and data-last (the newest value).

import { el } from "./dom.js";

const NS = "http://www.w3.org/2000/svg";
const MINUS = "\u2212";

function svgEl(tag, attrs = {}) {
  const n = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) if (v != null) n.setAttribute(k, String(v));
  return n;
}

/** About `count` round tick values covering [lo, hi]. */
export function niceTicks(lo, hi, count = 4) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= raw) || 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function tickText(v, step) {
  const a = Math.abs(v);
  let s;
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) s = v.toExponential(1);
  else {
    const dec = Math.max(0, Math.min(6, -Math.floor(Math.log10(step || 1) + 1e-9)));
    s = v.toFixed(dec);
  }
  return s.replace("-", MINUS);
}

/**
 * A time plot: `new TimePlot(container, {series, unit, window})`, then `push(t, {key: value})`.
 * series: [{key, label, color, width?, dash?}]; `refLines`: [{y, color}] drawn dashed (targets).
 */
export class TimePlot {
  constructor(container, { series = [], unit = "", window: span = 10, title = "" } = {}) {
    this.container = container;
    this.window = span;
    this.unit = unit;
    this.series = [];
    this.data = []; // [{t, v: {key: value}}]
    this.refLines = [];
    this.pending = false;
    this.size = { w: 0, h: 0 };
    this.svg = svgEl("svg", { class: "tplot-svg", role: "img", "aria-label": title });
    this.svg.dataset.points = "0";
    this.legend = el("div", { class: "tplot-legend" });
    container.replaceChildren(this.svg, this.legend);
    this.setSeries(series);
    if (globalThis.ResizeObserver) {
      this.ro = new ResizeObserver(() => this.schedule());
      this.ro.observe(this.svg);
    }
  }

  setSeries(series) {
    this.series = series.map((s) => ({ width: 1.8, ...s }));
    this.legend.replaceChildren(
      ...this.series.map((s) => {
        const item = el("span", { class: "tplot-item", dataset: { series: s.key }, style: `--c:${s.color}` });
        item.append(el("span", { class: `tplot-swatch${s.dash ? " dashed" : ""}` }), el("span", { class: "tplot-label", text: s.label }), el("span", { class: "tplot-value" }));
        return item;
      }),
    );
    this.schedule();
  }

  /** Change the legend labels only (language switch). */
  relabel(labels) {
    for (const s of this.series) {
      if (labels[s.key] != null) s.label = labels[s.key];
      const item = this.legend.querySelector(`[data-series="${CSS.escape(s.key)}"] .tplot-label`);
      if (item) item.textContent = s.label;
    }
    this.schedule();
  }

  setUnit(unit) {
    this.unit = unit;
    this.schedule();
  }

  setRefLines(lines) {
    this.refLines = lines || [];
    this.schedule();
  }

  clear() {
    this.data = [];
    this.svg.dataset.points = "0";
    for (const v of this.legend.querySelectorAll(".tplot-value")) v.textContent = "";
    this.schedule();
  }

  /** Add a sample (time in s). Older samples than the window (plus a margin) are dropped. */
  push(t, values, format = (v) => v.toFixed(3)) {
    const last = this.data[this.data.length - 1];
    if (last && t < last.t) this.data = []; // time went back: a new run
    if (last && t === last.t) this.data[this.data.length - 1] = { t, v: values };
    else this.data.push({ t, v: values });
    const cut = t - this.window * 1.1;
    let k = 0;
    while (k < this.data.length && this.data[k].t < cut) k++;
    if (k) this.data.splice(0, k);
    this.svg.dataset.points = String(this.data.length);
    for (const s of this.series) {
      const item = this.legend.querySelector(`[data-series="${CSS.escape(s.key)}"] .tplot-value`);
      const v = values[s.key];
      if (item) item.textContent = Number.isFinite(v) ? `= ${format(v, s.key).replace("-", MINUS)}` : "";
    }
    this.schedule();
  }

  schedule() {
    if (this.pending) return;
    this.pending = true;
    const run = () => {
      if (!this.pending) return;
      this.pending = false;
      this.draw();
    };
    requestAnimationFrame(run);
    setTimeout(run, 120); // rAF pauses in background tabs and is slow while software WebGL draws
  }

  destroy() {
    this.ro?.disconnect();
    this.pending = false;
  }

  draw() {
    const svg = this.svg;
    const w = Math.max(120, Math.round(svg.clientWidth || 320));
    const h = Math.max(80, Math.round(svg.clientHeight || 160));
    svg.setAttribute("viewBox", `0 0 ${w} ${h}`);
    const m = { l: 52, r: 10, t: 16, b: 20 }; // the unit and "t [s]" sit in the top margin
    const pw = w - m.l - m.r;
    const ph = h - m.t - m.b;
    const data = this.data;
    const tEnd = data.length ? Math.max(data[data.length - 1].t, this.window) : this.window;
    const tStart = tEnd - this.window;
    const visible = data.filter((d) => d.t >= tStart - 1e-9);
    let lo = Infinity;
    let hi = -Infinity;
    for (const d of visible) {
      for (const s of this.series) {
        const v = d.v[s.key];
        if (Number.isFinite(v)) {
          lo = Math.min(lo, v);
          hi = Math.max(hi, v);
        }
      }
    }
    for (const r of this.refLines) {
      if (Number.isFinite(r.y)) {
        lo = Math.min(lo, r.y);
        hi = Math.max(hi, r.y);
      }
    }
    if (!Number.isFinite(lo)) {
      lo = -1;
      hi = 1;
    }
    // a flat signal gets a small band around it, so rounding noise does not fill the plot
    const minSpan = Math.max(Math.abs(lo), Math.abs(hi)) * 0.02 || 1e-3;
    if (hi - lo < minSpan) {
      const mid = (hi + lo) / 2;
      lo = mid - minSpan / 2;
      hi = mid + minSpan / 2;
    }
    const pad = (hi - lo) * 0.08;
    lo -= pad;
    hi += pad;
    const X = (t) => m.l + ((t - tStart) / this.window) * pw;
    const Y = (v) => m.t + (1 - (v - lo) / (hi - lo)) * ph;

    const g = [];
    const yt = niceTicks(lo, hi, Math.max(2, Math.min(5, Math.floor(ph / 34))));
    const ystep = yt.length > 1 ? yt[1] - yt[0] : hi - lo;
    for (const v of yt) {
      const y = Y(v);
      g.push(svgEl("line", { x1: m.l, x2: w - m.r, y1: y, y2: y, class: v === 0 ? "tp-zero" : "tp-grid" }));
      const tx = svgEl("text", { x: m.l - 5, y: y + 3.5, class: "tp-tick", "text-anchor": "end" });
      tx.textContent = tickText(v, ystep);
      g.push(tx);
    }
    for (const tv of niceTicks(tStart, tEnd, Math.max(2, Math.min(10, Math.floor(pw / 60))))) {
      if (tv < tStart - 1e-9) continue;
      const x = X(tv);
      g.push(svgEl("line", { x1: x, x2: x, y1: m.t, y2: m.t + ph, class: "tp-grid" }));
      const tx = svgEl("text", { x, y: h - 5, class: "tp-tick", "text-anchor": "middle" });
      tx.textContent = `${tickText(tv, 1)}`;
      g.push(tx);
    }
    const unit = svgEl("text", { x: m.l - 5, y: m.t - 5, class: "tp-unit", "text-anchor": "end" });
    unit.textContent = this.unit ? `[${this.unit}]` : "";
    const tlabel = svgEl("text", { x: w - m.r, y: m.t - 5, class: "tp-unit", "text-anchor": "end" });
    tlabel.textContent = "t [s]";
    g.push(svgEl("rect", { x: m.l, y: m.t, width: pw, height: ph, class: "tp-frame" }));
    for (const r of this.refLines) {
      if (!Number.isFinite(r.y)) continue;
      g.push(svgEl("line", { x1: m.l, x2: w - m.r, y1: Y(r.y), y2: Y(r.y), stroke: r.color, class: "tp-ref" }));
    }
    for (const s of this.series) {
      let d = "";
      let count = 0;
      for (const p of visible) {
        const v = p.v[s.key];
        if (!Number.isFinite(v)) continue;
        d += `${count ? "L" : "M"}${X(p.t).toFixed(1)},${Y(v).toFixed(1)}`;
        count++;
      }
      const path = svgEl("path", {
        d: d || "M0,0",
        fill: "none",
        stroke: s.color,
        "stroke-width": s.width,
        "stroke-dasharray": s.dash || null,
        "stroke-linejoin": "round",
        class: "tp-line",
        "data-series": s.key,
        "data-count": count,
      });
      if (!d) path.setAttribute("visibility", "hidden");
      const lastV = visible.length ? visible[visible.length - 1].v[s.key] : null;
      if (Number.isFinite(lastV)) path.dataset.last = String(lastV);
      g.push(path);
    }
    g.push(unit, tlabel);
    svg.replaceChildren(...g);
  }
}

/**
 * A log-scale plot of y over integer x: `drawLogPlot(svg, {x: [..], series: [{key, label, color,
 * points: [[x, y]], dash?, markers?}], xLabel, yLabel})`. Returns nothing; redraw on resize.
 */
export function drawLogPlot(svg, { series, xLabel = "", yLabel = "", xMin, xMax }) {
  const w = Math.max(240, Math.round(svg.clientWidth || 640));
  const h = Math.max(160, Math.round(svg.clientHeight || 360));
  svg.setAttribute("viewBox", `0 0 ${w} ${h}`);
  const m = { l: 64, r: 14, t: 12, b: 40 };
  const pw = w - m.l - m.r;
  const ph = h - m.t - m.b;
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of series) {
    for (const [, y] of s.points) {
      if (y > 0) {
        lo = Math.min(lo, y);
        hi = Math.max(hi, y);
      }
    }
  }
  const e0 = Math.floor(Math.log10(lo));
  const e1 = Math.ceil(Math.log10(hi));
  const X = (x) => m.l + ((x - xMin) / (xMax - xMin)) * pw;
  const Y = (y) => m.t + (1 - (Math.log10(y) - e0) / (e1 - e0)) * ph;
  const g = [];
  for (let e = e0; e <= e1; e++) {
    const y = Y(10 ** e);
    g.push(svgEl("line", { x1: m.l, x2: w - m.r, y1: y, y2: y, class: "tp-grid strong" }));
    const tx = svgEl("text", { x: m.l - 6, y: y + 4, class: "tp-tick", "text-anchor": "end" });
    tx.textContent = e <= 3 ? String(10 ** e) : `10${String(e).replace(/\d/g, (c) => "⁰¹²³⁴⁵⁶⁷⁸⁹"[c])}`;
    g.push(tx);
    if (e < e1) {
      for (const f of [2, 5]) {
        const yy = Y(f * 10 ** e);
        g.push(svgEl("line", { x1: m.l, x2: w - m.r, y1: yy, y2: yy, class: "tp-grid" }));
      }
    }
  }
  for (let x = xMin; x <= xMax; x++) {
    const xx = X(x);
    g.push(svgEl("line", { x1: xx, x2: xx, y1: m.t, y2: m.t + ph, class: "tp-grid" }));
    const tx = svgEl("text", { x: xx, y: m.t + ph + 16, class: "tp-tick", "text-anchor": "middle" });
    tx.textContent = String(x);
    g.push(tx);
  }
  g.push(svgEl("rect", { x: m.l, y: m.t, width: pw, height: ph, class: "tp-frame" }));
  const xl = svgEl("text", { x: m.l + pw / 2, y: h - 4, class: "tp-unit", "text-anchor": "middle" });
  xl.textContent = xLabel;
  const yl = svgEl("text", { x: 14, y: m.t + ph / 2, class: "tp-unit", "text-anchor": "middle", transform: `rotate(-90 14 ${m.t + ph / 2})` });
  yl.textContent = yLabel;
  g.push(xl, yl);
  for (const s of series) {
    const pts = s.points.filter(([, y]) => y > 0);
    const d = pts.map(([x, y], k) => `${k ? "L" : "M"}${X(x).toFixed(1)},${Y(y).toFixed(1)}`).join("");
    g.push(
      svgEl("path", {
        d,
        fill: "none",
        stroke: s.color,
        "stroke-width": s.width || 2.2,
        "stroke-dasharray": s.dash || null,
        class: "tp-line",
        "data-series": s.key,
        "data-count": pts.length,
      }),
    );
    if (s.markers) {
      for (const [x, y] of pts) {
        const c = svgEl("circle", { cx: X(x), cy: Y(y), r: 3.4, fill: s.color, class: "tp-marker", "data-series": s.key });
        const title = svgEl("title");
        title.textContent = `${s.label}: n = ${x}, ${Math.round(y)}`;
        c.append(title);
        g.push(c);
      }
    }
  }
  svg.replaceChildren(...g);
}
