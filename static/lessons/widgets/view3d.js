// A tiny 3-D view in SVG for the lessons' figures (orthographic, drag / arrow keys / buttons to rotate).

import { el } from "/static/js/modes/shared/dom.js";

import { arrow, s } from "./common.js";

// World z is up. A scene is a list of items in world coordinates (metres), drawn back to front:
//   { line: [a, b], color, width, dash, opacity }     { poly: [p…], fill, stroke, width }
//   { arrow: [a, b], color, width, label }            { dot: p, r, color }
//   { path: [p…], color, width, dash }  (split into segments, each depth-sorted)
//   { text: p, label, color, size, dx, dy }  (labels are drawn last, on top)
//   { ellipse: { c, M } }  (a projected ellipsoid's outline: centre c, 3×3 matrix M = R diag(a²) Rᵀ)

export const V3 = {
  add: (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
  sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
  mul: (a, k) => [a[0] * k, a[1] * k, a[2] * k],
  cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
  norm: (a) => Math.hypot(a[0], a[1], a[2]),
  /** a vector scaled by k, its length capped at cap (long arrows stay inside the figure) */
  scaled: (a, k, cap) => {
    const n = Math.hypot(a[0], a[1], a[2]) * k;
    const f = n > cap ? (k * cap) / n : k;
    return [a[0] * f, a[1] * f, a[2] * f];
  },
};

export function view3d({ width, height, scale, center = [0, 0, 0], az = 0.65, el: elev = 0.42, lang, label = "" }) {
  const L = lang === "de"
    ? { left: "Ansicht nach links drehen", right: "Ansicht nach rechts drehen", up: "Ansicht kippen", reset: "Ansicht zurücksetzen", hint: "Ziehen oder Pfeiltasten: drehen" }
    : { left: "rotate view left", right: "rotate view right", up: "tilt view", reset: "reset view", hint: "drag or arrow keys: rotate" };
  const svg = s("svg", { viewBox: `0 0 ${width} ${height}`, class: "view3d", role: "img", tabindex: "0", "aria-label": `${label} (${L.hint})` });
  svg.style.width = `${width}px`;
  const home = { az, el: elev };
  const st = { az, el: elev };
  let scene = () => [];
  const btn = (text, title, fn) => {
    const b = el("button", { type: "button", class: "view-btn", title, "aria-label": title, text });
    b.addEventListener("click", () => { fn(); redraw(); });
    return b;
  };
  const clampEl = () => { st.el = Math.max(-1.45, Math.min(1.45, st.el)); };
  const bar = el("div", { class: "view-bar" },
    btn("⟲", L.left, () => { st.az -= Math.PI / 12; }),
    btn("⟳", L.right, () => { st.az += Math.PI / 12; }),
    btn("⤒", L.up, () => { st.el = st.el > 1.0 ? 0.0 : st.el + Math.PI / 12; clampEl(); }),
    btn(lang === "de" ? "Ansicht zurücksetzen" : "reset view", L.reset, () => { st.az = home.az; st.el = home.el; }),
    el("span", { class: "view-hint", text: L.hint }));
  bar.querySelector("button:last-of-type").classList.add("reset-view");
  const el_ = el("div", { class: "view3d-wrap" }, svg, bar);
  let drag = null;
  svg.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY, az: st.az, el: st.el };
    svg.setPointerCapture(e.pointerId);
    svg.classList.add("dragging");
  });
  svg.addEventListener("pointermove", (e) => {
    if (!drag) return;
    st.az = drag.az - (e.clientX - drag.x) * 0.01;
    st.el = drag.el + (e.clientY - drag.y) * 0.01;
    clampEl();
    redraw();
  });
  const end = () => { drag = null; svg.classList.remove("dragging"); };
  svg.addEventListener("pointerup", end);
  svg.addEventListener("pointercancel", end);
  svg.addEventListener("keydown", (e) => {
    const k = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] }[e.key];
    if (!k) return;
    e.preventDefault();
    st.az += k[0] * Math.PI / 24;
    st.el += k[1] * Math.PI / 24;
    clampEl();
    redraw();
  });
  const basis = () => {
    const ca = Math.cos(st.az), sa = Math.sin(st.az), ce = Math.cos(st.el), se = Math.sin(st.el);
    return { d: [ce * ca, ce * sa, se], r: [-sa, ca, 0], u: [-se * ca, -se * sa, ce] };
  };
  function redraw() {
    const { d, r, u } = basis();
    const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const P = (p) => {
      const q = V3.sub(p, center);
      return [width / 2 + scale * dot(q, r), height / 2 - scale * dot(q, u)];
    };
    const depth = (p) => dot(V3.sub(p, center), d);
    const items = [], labels = [];
    for (const it of scene()) {
      if (it.text) labels.push(it);
      else if (it.path) {
        for (let k = 1; k < it.path.length; k++) items.push({ ...it, path: undefined, line: [it.path[k - 1], it.path[k]] });
      } else items.push(it);
    }
    const z = (it) => {
      const pts = it.line || it.arrow || it.poly || [it.dot || it.ellipse.c];
      return pts.reduce((acc, p) => acc + depth(p), 0) / pts.length + (it.lift || 0);
    };
    items.sort((a, b) => z(a) - z(b));
    const out = [];
    for (const it of items) {
      if (it.line) {
        const [[x1, y1], [x2, y2]] = it.line.map(P);
        out.push(s("line", { x1, y1, x2, y2, stroke: it.color, "stroke-width": it.width || 1.2, "stroke-linecap": "round", ...(it.dash ? { "stroke-dasharray": it.dash } : {}), ...(it.opacity ? { "stroke-opacity": it.opacity } : {}) }));
      } else if (it.poly) {
        out.push(s("polygon", { points: it.poly.map((p) => P(p).join(",")).join(" "), fill: it.fill || "none", stroke: it.stroke || "none", "stroke-width": it.width || 1 }));
      } else if (it.arrow) {
        const [[x1, y1], [x2, y2]] = it.arrow.map(P);
        out.push(arrow(x1, y1, x2, y2, it.color, it.width || 2.4));
      } else if (it.dot) {
        const [cx, cy] = P(it.dot);
        out.push(s("circle", { cx, cy, r: it.r || 4, fill: it.color, stroke: "#fff", "stroke-width": 1.2 }));
      } else if (it.ellipse) {
        // outline of {c + R diag(a) s : |s| ≤ 1} under this projection: the 2×2 matrix J M Jᵀ
        const { c, M } = it.ellipse;
        const J = [r, u];
        const m = [0, 1].map((i) => [0, 1].map((j) => dot(J[i], [0, 1, 2].map((k) => dot(M[k], J[j])))));
        const l00 = Math.sqrt(Math.max(m[0][0], 1e-12)), l10 = m[1][0] / l00, l11 = Math.sqrt(Math.max(m[1][1] - l10 * l10, 0));
        const [cx, cy] = P(c);
        const pts = [];
        for (let k = 0; k < 72; k++) {
          const t = (k / 72) * 2 * Math.PI, a = Math.cos(t), b = Math.sin(t);
          pts.push(`${cx + scale * l00 * a},${cy - scale * (l10 * a + l11 * b)}`);
        }
        out.push(s("polygon", { points: pts.join(" "), fill: it.fill, stroke: it.stroke || "none", "stroke-width": 1 }));
      }
    }
    for (const it of labels) {
      const [x, y] = P(it.text);
      const size = it.size || 13;
      const sub = it.sub ? s("tspan", { dy: size * 0.3, "font-size": size * 0.72, text: it.sub }) : null;
      out.push(s("text", { x: x + (it.dx ?? 5), y: y + (it.dy ?? -5), fill: it.color || "#333", "font-size": size, "font-weight": it.weight || 650, class: "label3d" }, s("tspan", { text: it.label }), sub));
    }
    svg.replaceChildren(...out);
  }
  return {
    el: el_, svg, view: st,
    setScene(fn) { scene = fn; redraw(); },
    setCenter(c, k) { center = c; if (k) scale = k; redraw(); },
    redraw,
  };
}

const unitAxes = [["x", [1, 0, 0], "#d62728"], ["y", [0, 1, 0], "#2ca02c"], ["z", [0, 0, 1], "#1f77b4"]];

/** the three axes of a frame at origin o (columns of R), length len, labelled x_name …; thin when faint */
export function frameItems(o, R, len, name, { faint = false, color = null } = {}) {
  const out = [];
  for (let j = 0; j < 3; j++) {
    const [ax, , c] = unitAxes[j];
    const e = [R[0][j], R[1][j], R[2][j]];
    const tip = V3.add(o, V3.mul(e, len));
    out.push({ arrow: [o, tip], color: color || c, width: faint ? 1.3 : 1.8 });
    if (!faint || name !== "C") out.push({ text: tip, label: ax, sub: name, color: color || c, size: faint ? 12 : 13.5 });
  }
  return out;
}

export const EYE = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
