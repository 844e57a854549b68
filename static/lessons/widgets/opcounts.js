// Lesson 9: the lecture's operation counts of Newton–Euler and Lagrange for n = 1 … 12
// (from /api/lessons/widgets/opcounts).

import { fmt as fmtNumber } from "/static/js/format.js";
import { api } from "/static/js/api.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

import { cellValue, s, slider } from "./common.js";

export function opcountsWidget(root, cfg, { lang, notation }) {
  const COLORS = notation.COLOURS;
  const fmt = (v, d = 3) => fmtNumber(v, d, lang);
  const n = slider({ name: "n", label: "n", min: 1, max: 12, step: 1, value: Number(cfg.n ?? 6), fmt });
  const svg = s("svg", { viewBox: "0 0 520 320", class: "chart", role: "img" });
  const out = el("div", { class: "matrices" });
  root.replaceChildren(el("div", { class: "widget-controls" }, n.el), el("div", { class: "widget-body" }, svg, out));
  const names = lang === "de"
    ? { ne_mul: "Newton–Euler, Mult.", ne_add: "Newton–Euler, Add.", lagrange_mul: "Lagrange, Mult.", lagrange_add: "Lagrange, Add." }
    : { ne_mul: "Newton–Euler, mult.", ne_add: "Newton–Euler, add.", lagrange_mul: "Lagrange, mult.", lagrange_add: "Lagrange, add." };
  const col = { ne_mul: COLORS.gravity, ne_add: "#7fbf7f", lagrange_mul: COLORS.friction, lagrange_add: "#ee9a9a" };
  let rows = null;
  const X = (k) => 60 + ((k - 1) / 11) * 430;
  const Y = (v) => 290 - ((Math.log10(Math.max(v, 1)) - 1) / 5) * 270;
  const draw = () => {
    svg.replaceChildren();
    for (let e = 1; e <= 6; e++) {
      svg.append(s("line", { x1: 60, x2: 490, y1: Y(10 ** e), y2: Y(10 ** e), stroke: "#e3e7ec" }));
      svg.append(s("text", { x: 52, y: Y(10 ** e) + 4, "text-anchor": "end", "font-size": 11, fill: "#4f5866", text: `10${"⁰¹²³⁴⁵⁶⁷⁸⁹"[e]}` }));
    }
    for (let k = 1; k <= 12; k++) svg.append(s("text", { x: X(k), y: 308, "text-anchor": "middle", "font-size": 11, fill: "#4f5866", text: String(k) }));
    for (const key of Object.keys(names)) {
      svg.append(s("polyline", { points: rows.map((r) => `${X(r.n)},${Y(r[key])}`).join(" "), fill: "none", stroke: col[key], "stroke-width": 2.2 }));
    }
    const r = rows[n.value - 1];
    svg.append(s("line", { x1: X(n.value), x2: X(n.value), y1: 15, y2: 290, stroke: "#222", "stroke-dasharray": "3 3" }));
    for (const key of Object.keys(names)) svg.append(s("circle", { cx: X(n.value), cy: Y(r[key]), r: 4, fill: col[key] }));
    const t = el("table", { class: "widget-table" });
    for (const key of Object.keys(names)) {
      t.append(el("tr", {}, el("th", {}, el("i", { class: "swatch", style: `--part:${col[key]}` }), ` ${names[key]}`), cellValue(el("td", { class: "num", "data-count": key, text: String(r[key]) }), r[key])));
    }
    t.append(el("tr", {}, tex(el("th"), "N_{L}/N_{NE}\\ (\\times)"), cellValue(el("td", { class: "num", "data-count": "ratio_mul", text: fmt(r.ratio_mul, 1) }), r.ratio_mul)));
    out.replaceChildren(t);
  };
  api("/api/lessons/widgets/opcounts?n_max=12").then((d) => { rows = d; draw(); }).catch((exc) => out.replaceChildren(el("p", { class: "error-line", text: exc.message })));
  n.input.addEventListener("input", () => rows && draw());
}
