// Shared pieces of the lessons' figures: SVG elements, sliders, arrows, number cells, TeX matrices.
// HTML elements come from the lab's `el` (/static/js/modes/shared/dom.js), numbers from /static/js/format.js.

import { texNumber } from "/static/js/format.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

const SVG = "http://www.w3.org/2000/svg";

/** An SVG element: `s("line", {x1, …, text: "label"}, child, …)`. */
export function s(tag, attrs = {}, ...kids) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of kids) if (c != null) e.append(c);
  return e;
}

/** A TeX matrix of numbers (German decimal commas for lang "de"). */
export function texMatrix(M, lang, d = 3, env = "bmatrix") {
  const rows = M.map((r) => (Array.isArray(r) ? r : [r]).map((x) => texNumber(x, d, lang)).join(" & "));
  return `\\begin{${env}}${rows.join(" \\\\ ")}\\end{${env}}`;
}

/** A TeX column vector. */
export const texVec = (v, lang, d = 3) => texMatrix(v.map((x) => [x]), lang, d, "pmatrix");

export function slider({ name, label, min, max, step, value, unit = "", fmt }) {
  const input = el("input", { type: "range", min, max, step, value: String(value), "data-param": name });
  const out = el("output", { class: "slider-value" });
  const show = () => {
    out.textContent = `${fmt(Number(input.value), step < 1 ? (step < 0.1 ? 2 : 1) : 0)}${unit ? ` ${unit}` : ""}`;
  };
  show();
  input.addEventListener("input", show);
  const lab = el("label", { class: "slider" }, tex(el("span", { class: "slider-label" }), label), input, out);
  return { el: lab, input, get value() { return Number(input.value); } };
}

/** fetch JSON, latest request wins (an older answer arriving late is dropped). */
export function latest(fn) {
  let n = 0;
  return async (...args) => {
    const mine = ++n;
    const res = await fn(...args);
    return mine === n ? res : null;
  };
}

export function arrow(x1, y1, x2, y2, color, width = 2.5, label = "") {
  const g = s("g", { class: "arrow" });
  const dx = x2 - x1, dy = y2 - y1;
  const len = Math.hypot(dx, dy);
  g.append(s("line", { x1, y1, x2, y2, stroke: color, "stroke-width": width, "stroke-linecap": "round" }));
  if (len > 4) {
    const ux = dx / len, uy = dy / len, hs = Math.min(10, len * 0.4);
    const p = `${x2},${y2} ${x2 - ux * hs - uy * hs * 0.5},${y2 - uy * hs + ux * hs * 0.5} ${x2 - ux * hs + uy * hs * 0.5},${y2 - uy * hs - ux * hs * 0.5}`;
    g.append(s("polygon", { points: p, fill: color }));
  }
  if (label) g.append(s("text", { x: x2 + 5, y: y2 - 5, fill: color, "font-size": 13, "font-weight": 600, text: label }));
  return g;
}

export function cellValue(node, v) {
  node.dataset.value = Array.isArray(v) ? JSON.stringify(v) : String(v);
  return node;
}

/** Isometric projection of (x, y, z) (m) to SVG pixels: scale k, centre (cx, cy). */
export function iso([x, y, z], k, cx, cy) {
  return [cx + (x - y) * 0.866 * k, cy + (x + y) * 0.5 * k - z * k];
}
