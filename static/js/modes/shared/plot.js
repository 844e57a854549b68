// Plots drawn by uPlot (vendored in static/vendor/uplot/, see its README; no CDN): a scrolling time
// plot for the simulation (the last ~10 s) and a log-scale plot for the comparison page. uPlot draws
// the canvas (axes, grid, lines, points); this file keeps what the pages need around it: an HTML
// legend with the newest values (translatable, readable on a projector), the y range with a minimum
// span, dashed target lines, and the test hooks.
//
// Test hooks: the chart element .tplot-chart carries data-points (samples in the window) and
// data-draws (canvas redraws so far); each legend item [data-series="<key>"] carries data-color,
// data-count (finite points of the series in the visible window, as handed to uPlot), data-last (the
// newest value), data-min / data-max (over the visible window); LogPlot items also data-markers.

import { el } from "./dom.js";
import { fmt, int, localize } from "../../format.js";
import { exportBar } from "./plot_export.js";

const SCRIPT = "/static/vendor/uplot/uPlot.iife.min.js";
const STYLE = "/static/vendor/uplot/uPlot.min.css";
const MINUS = "\u2212";

function loadUPlot() {
  if (!document.querySelector(`link[href="${STYLE}"]`)) document.head.append(el("link", { rel: "stylesheet", href: STYLE }));
  if (globalThis.uPlot) return Promise.resolve(globalThis.uPlot);
  return new Promise((resolve, reject) => {
    const s = el("script", { src: SCRIPT });
    s.onload = () => resolve(globalThis.uPlot);
    s.onerror = () => reject(new Error(`${SCRIPT} could not be loaded`));
    document.head.append(s);
  });
}

const uPlot = await loadUPlot();

/** The page's colours and font (static/css/app.css) for the canvas. */
function theme() {
  const css = getComputedStyle(document.documentElement);
  const v = (name, fallback) => css.getPropertyValue(name).trim() || fallback;
  return { muted: v("--muted", "#4f5866"), font: v("--font", "system-ui, sans-serif"), grid: "#e6eaef", frame: "#c9d0d8" };
}

function dashArray(dash) {
  if (!dash) return undefined;
  return Array.isArray(dash) ? dash : String(dash).split(/[\s,]+/).map(Number);
}

/** Tick labels with a real minus sign, exponent form for huge or tiny values. */
function tickText(v, step) {
  const a = Math.abs(v);
  let s;
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) s = v.toExponential(1);
  else s = v.toFixed(stepDecimals(step));
  return localize(s.replace("-", MINUS));
}

/** The decimals that show a tick step exactly (0.025 → 3, 0.5 → 1, 20 → 0), at most 6. */
function stepDecimals(step) {
  const st = Math.abs(step) || 1;
  let d = Math.max(0, -Math.floor(Math.log10(st) + 1e-9));
  while (d < 6 && Math.abs(st * 10 ** d - Math.round(st * 10 ** d)) > 1e-6 * st * 10 ** d) d++;
  return Math.min(6, d);
}

/** A y axis wide enough for its longest tick label (uPlot's `size` hook; 11 px font). */
function ySize(u, values, axisIdx, cycleNum) {
  const axis = u.axes[axisIdx];
  if (cycleNum > 1) return axis._size; // settled: keep it (uPlot recomputes until the size is stable)
  const longest = Math.max(1, ...(values || []).map((v) => String(v).length));
  return Math.ceil(longest * 6.6) + 18;
}

function axis(th, extra = {}) {
  return {
    stroke: th.muted,
    font: `11px ${th.font}`,
    labelFont: `600 11px ${th.font}`,
    grid: { stroke: th.grid, width: 1 },
    ticks: { stroke: th.frame, width: 1, size: 4 },
    ...extra,
  };
}

/** The shared HTML legend: a swatch, the label and a value per series. */
class Legend {
  constructor(extraClass = "") {
    this.node = el("div", { class: `tplot-legend ${extraClass}`.trim() });
    this.items = new Map();
  }

  set(series) {
    this.items.clear();
    this.node.replaceChildren(
      ...series.map((s) => {
        const label = el("span", { class: "tplot-label", text: s.label });
        const value = el("span", { class: "tplot-value" });
        const item = el("span", { class: "tplot-item", dataset: { series: s.key, color: s.color }, style: `--c:${s.color}` },
          el("span", { class: `tplot-swatch${s.dash ? " dashed" : ""}` }), label, value);
        this.items.set(s.key, { item, label, value });
        return item;
      }),
    );
  }

  item(key) {
    return this.items.get(key);
  }
}

/** Follow the element's size (uPlot needs pixel sizes); calls `fn(width, height)`. */
function watchSize(node, fn) {
  if (!globalThis.ResizeObserver) return null;
  const ro = new ResizeObserver(() => fn(Math.round(node.clientWidth), Math.round(node.clientHeight)));
  ro.observe(node);
  return ro;
}

/**
 * A time plot: `new TimePlot(container, {series, unit, window, title})`, then `push(t, {key: value})`.
 * series: [{key, label, color, width?, dash?}]; `setRefLines([{y, color}])` draws dashed lines
 * (targets). Samples older than the window (plus a margin) are dropped; time going back clears it.
 */
export class TimePlot {
  constructor(container, { series = [], unit = "", window: span = 10, title = "", minSpan = 0, name = "plot" } = {}) {
    this.window = span;
    this.title = title;
    this.name = name;
    this.minSpan = minSpan; // the smallest y span shown, in the plot's unit
    this.unit = unit;
    this.series = [];
    this.data = []; // [{t, v: {key: value}}]
    this.refLines = [];
    this.pending = false;
    this.draws = 0;
    this.chart = el("div", { class: "tplot-chart", role: "img", "aria-label": title, dataset: { points: "0", draws: "0" } });
    this.legend = new Legend();
    this.exports = exportBar(() => this.exportData());
    container.replaceChildren(this.chart, this.legend.node, this.exports);
    this.setSeries(series);
    this.ro = watchSize(this.chart, (w, h) => {
      if (this.u && w > 0 && h > 0 && (w !== this.u.width || h !== this.u.height)) this.u.setSize({ width: w, height: h });
    });
  }

  /** New series (another joint, another language): the chart is built again, the samples kept. */
  setSeries(series) {
    this.series = series.map((s) => ({ width: 1.8, ...s }));
    this.legend.set(this.series);
    this.u?.destroy();
    const th = theme();
    const w = Math.max(120, this.chart.clientWidth || 320);
    const h = Math.max(80, this.chart.clientHeight || 150);
    this.u = new uPlot(
      {
        width: w,
        height: h,
        legend: { show: false },
        cursor: { show: false },
        padding: [14, 8, 0, 0],
        scales: {
          x: { time: false, range: () => this.xRange() },
          y: { range: () => this.yRange() },
        },
        axes: [
          axis(th, { label: "t [s]", labelSize: 16, size: 22, values: (u, vals) => vals.map((v) => tickText(v, vals.length > 1 ? Math.abs(vals[1] - vals[0]) : 1)) }),
          axis(th, {
            label: () => (this.unit ? `[${this.unit}]` : ""),
            labelSize: 14,
            size: ySize,
            values: (u, vals) => vals.map((v) => tickText(v, vals.length > 1 ? Math.abs(vals[1] - vals[0]) : 1)),
          }),
        ],
        series: [{}, ...this.series.map((s) => ({ stroke: s.color, width: s.width, dash: dashArray(s.dash), points: { show: false }, spanGaps: false }))],
        hooks: { draw: [(u) => this.drawRefLines(u)] },
      },
      (this.cols = this.arrays()),
      this.chart,
    );
    this.schedule();
  }

  /** Change the legend labels only (language switch). */
  relabel(labels) {
    for (const s of this.series) {
      if (labels[s.key] != null) s.label = labels[s.key];
      const it = this.legend.item(s.key);
      if (it) it.label.textContent = s.label;
    }
  }

  setUnit(unit, minSpan = this.minSpan) {
    this.unit = unit;
    this.minSpan = minSpan;
    this.schedule();
  }

  setRefLines(lines) {
    this.refLines = (lines || []).filter((r) => Number.isFinite(r.y));
    this.schedule();
  }

  clear() {
    this.data = [];
    this.chart.dataset.points = "0";
    for (const s of this.series) this.legend.item(s.key).value.textContent = "";
    this.schedule();
  }

  /** Add a sample (time in s); `format(v, key)` writes the legend's value. */
  push(t, values, format = (v) => fmt(v, 3)) {
    const last = this.data[this.data.length - 1];
    if (last && t < last.t) this.data = []; // time went back: a new run
    if (last && t === last.t) this.data[this.data.length - 1] = { t, v: values };
    else this.data.push({ t, v: values });
    const cut = t - this.window * 1.1;
    let k = 0;
    while (k < this.data.length && this.data[k].t < cut) k++;
    if (k) this.data.splice(0, k);
    this.chart.dataset.points = String(this.data.length);
    for (const s of this.series) {
      const v = values[s.key];
      this.legend.item(s.key).value.textContent = Number.isFinite(v) ? `= ${format(v, s.key).replace("-", MINUS)}` : "";
    }
    this.schedule();
  }

  destroy() {
    this.ro?.disconnect();
    this.pending = false;
    this.u?.destroy();
    this.u = null;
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

  xRange() {
    const d = this.data;
    const end = d.length ? Math.max(d[d.length - 1].t, this.window) : this.window;
    return [end - this.window, end];
  }

  /** What the export buttons save: the chart as drawn, every sample kept (CSV), labels with units. */
  exportData() {
    const d = this.data;
    const cols = [d.map((x) => x.t), ...this.series.map((s) => d.map((x) => (Number.isFinite(x.v[s.key]) ? x.v[s.key] : null)))];
    const unit = this.unit ? ` [${this.unit}]` : "";
    return {
      u: this.u, cols: this.arrays(), series: this.series, legend: this.legend, title: this.title, name: this.name,
      xLabel: "t [s]", yLabel: this.unit, headers: ["t [s]", ...this.series.map((s) => `${s.label}${unit}`)], csvCols: cols,
    };
  }

  /** The samples in the visible window, as uPlot's columns [t, series…] (null where not finite). */
  arrays() {
    const [t0] = this.xRange();
    const vis = this.data.filter((d) => d.t >= t0 - 1e-9);
    return [vis.map((d) => d.t), ...this.series.map((s) => vis.map((d) => (Number.isFinite(d.v[s.key]) ? d.v[s.key] : null)))];
  }

  yRange() {
    let lo = Infinity;
    let hi = -Infinity;
    for (const col of (this.cols || []).slice(1)) {
      for (const v of col) {
        if (v != null) {
          lo = Math.min(lo, v);
          hi = Math.max(hi, v);
        }
      }
    }
    for (const r of this.refLines) {
      lo = Math.min(lo, r.y);
      hi = Math.max(hi, r.y);
    }
    if (!Number.isFinite(lo)) [lo, hi] = [-1, 1];
    // a flat signal gets a small band around it, so rounding noise does not fill the plot
    const minSpan = Math.max(this.minSpan, Math.max(Math.abs(lo), Math.abs(hi)) * 0.02) || 1e-3;
    if (hi - lo < minSpan) {
      const mid = (hi + lo) / 2;
      [lo, hi] = [mid - minSpan / 2, mid + minSpan / 2];
    }
    const pad = (hi - lo) * 0.08;
    return [lo - pad, hi + pad];
  }

  drawRefLines(u) {
    const { ctx, bbox } = u;
    ctx.save();
    ctx.setLineDash([5 * devicePixelRatio, 4 * devicePixelRatio]);
    ctx.lineWidth = 1.3 * devicePixelRatio;
    ctx.globalAlpha = 0.8;
    for (const r of this.refLines) {
      const y = Math.round(u.valToPos(r.y, "y", true));
      ctx.strokeStyle = r.color;
      ctx.beginPath();
      ctx.moveTo(bbox.left, y);
      ctx.lineTo(bbox.left + bbox.width, y);
      ctx.stroke();
    }
    ctx.restore();
  }

  draw() {
    if (!this.u) return;
    const cols = this.arrays();
    this.cols = cols; // yRange() reads them while uPlot scales
    this.u.setData(cols, true);
    this.draws += 1;
    this.chart.dataset.draws = String(this.draws);
    this.series.forEach((s, k) => {
      const vals = cols[k + 1].filter((v) => v != null);
      const ds = this.legend.item(s.key).item.dataset;
      ds.count = String(vals.length);
      if (vals.length) {
        ds.last = String(vals[vals.length - 1]);
        ds.min = String(Math.min(...vals));
        ds.max = String(Math.max(...vals));
      } else {
        for (const a of ["last", "min", "max"]) delete ds[a];
      }
    });
  }
}

const SUPERSCRIPT = "⁰¹²³⁴⁵⁶⁷⁸⁹";

/**
 * A log-scale plot of y over x: `new LogPlot(container, {title})`, then `set({series: [{key, label,
 * color, points: [[x, y]], dash?, width?, markers?}], xLabel, yLabel})`. All series share the x values
 * of the first one; y ≤ 0 is left out. Hovering shows the values at an x in the legend.
 */
export class LogPlot {
  constructor(container, { title = "" } = {}) {
    this.chart = el("div", { class: "tplot-chart cmp-chart", role: "img", "aria-label": title, dataset: { points: "0", draws: "0" } });
    this.legend = new Legend("cmp-legend");
    this.title = title;
    this.exports = exportBar(() => this.u && {
      u: this.u, cols: this.cols, series: this.series, legend: this.legend, title: this.title, name: "opcounts",
      xLabel: this.xLabel, yLabel: this.yLabel, headers: [this.xLabel || "n", ...this.series.map((s) => s.label)],
    });
    container.replaceChildren(this.chart, this.legend.node, this.exports);
    this.draws = 0;
    this.ro = watchSize(this.chart, (w, h) => {
      if (this.u && w > 0 && h > 0 && (w !== this.u.width || h !== this.u.height)) this.u.setSize({ width: w, height: h });
    });
  }

  set({ series, xLabel = "", yLabel = "" }) {
    this.series = series;
    this.xLabel = xLabel;
    this.yLabel = yLabel;
    this.legend.set(series);
    const xs = [...new Set(series.flatMap((s) => s.points.map(([x]) => x)))].sort((a, b) => a - b);
    const cols = [xs, ...series.map((s) => {
      const by = new Map(s.points.map(([x, y]) => [x, y]));
      return xs.map((x) => (by.get(x) > 0 ? by.get(x) : null));
    })];
    this.cols = cols;
    this.u?.destroy();
    const th = theme();
    this.u = new uPlot(
      {
        width: Math.max(240, this.chart.clientWidth || 640),
        height: Math.max(160, this.chart.clientHeight || 360),
        legend: { show: false },
        cursor: { y: false, drag: { x: false, y: false }, points: { size: 9 } },
        padding: [12, 14, 0, 0],
        scales: { x: { time: false }, y: { distr: 3, log: 10 } },
        axes: [
          axis(th, { label: xLabel, labelSize: 20, size: 30, font: `12px ${th.font}`, labelFont: `600 12.5px ${th.font}`, incrs: [1], values: (u, v) => v.map(String) }),
          axis(th, {
            label: yLabel,
            labelSize: 22,
            size: 58,
            font: `12px ${th.font}`,
            labelFont: `600 12.5px ${th.font}`,
            // one tick and grid line per decade (uPlot's default also labels 2…9 × 10ᵏ: unreadable)
            splits: (u, i, min, max) => {
              const out = [];
              for (let e = Math.floor(Math.log10(min)); e <= Math.ceil(Math.log10(max)); e++) if (10 ** e >= min * 0.999 && 10 ** e <= max * 1.001) out.push(10 ** e);
              return out;
            },
            values: (u, vals) => vals.map((v) => {
              const e = Math.round(Math.log10(v));
              return e <= 3 ? String(10 ** e) : `10${String(e).replace(/\d/g, (c) => SUPERSCRIPT[c])}`;
            }),
          }),
        ],
        series: [{}, ...series.map((s) => ({
          stroke: s.color,
          width: s.width || 2.2,
          dash: dashArray(s.dash),
          spanGaps: true,
          points: s.markers ? { show: true, size: 7, fill: s.color, stroke: s.color } : { show: false },
        }))],
        hooks: { setCursor: [(u) => this.showValues(u.cursor.idx)] },
      },
      cols,
      this.chart,
    );
    this.draws += 1;
    this.chart.dataset.draws = String(this.draws);
    this.chart.dataset.points = String(xs.length);
    series.forEach((s, k) => {
      const ds = this.legend.item(s.key).item.dataset;
      const vals = cols[k + 1].filter((v) => v != null);
      ds.count = String(vals.length);
      ds.markers = String(s.markers ? vals.length : 0);
      if (vals.length) ds.last = String(vals[vals.length - 1]);
    });
  }

  showValues(idx) {
    if (!this.cols) return;
    this.series.forEach((s, k) => {
      const v = idx == null ? null : this.cols[k + 1][idx];
      this.legend.item(s.key).value.textContent = v == null ? "" : `n = ${this.cols[0][idx]}: ${int(v)}`;
    });
  }

  destroy() {
    this.ro?.disconnect();
    this.u?.destroy();
  }
}
