// Lesson 4: neighbouring links — ⁱuᵢ₊₁, ⁱuCᵢ and the warning ²₁R·¹uC₂ ≠ ²uC₂ (from
// /api/lessons/widgets/geometry).

import { fmt as fmtNumber } from "/static/js/format.js";
import { api } from "/static/js/api.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

import { cellValue, latest, s, slider, texVec } from "./common.js";

/**
 * Move the vectors' labels (text.vlabel) down, one by one, until none overlaps another label (the frame
 * names stay where they are): the arm's vectors are collinear, so their labels met at the midpoints.
 */
function declutter(svg) {
  if (!svg.isConnected) return;
  const placed = [...svg.querySelectorAll("text:not(.vlabel)")].map((t) => t.getBBox());
  const hit = (a, b) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
  for (const label of svg.querySelectorAll("text.vlabel")) {
    let box = label.getBBox();
    for (let k = 0; k < 12 && placed.some((p) => hit(box, p)); k++) {
      label.setAttribute("y", String(Number(label.getAttribute("y")) + box.height * 0.8));
      box = label.getBBox();
    }
    placed.push(box);
  }
}

export function geometryWidget(root, cfg, { lang, notation }) {
  const COLORS = notation.COLOURS;
  const fmt = (v, d = 3) => fmtNumber(v, d, lang);
  const t1 = slider({ name: "theta1", label: "\\theta_1", min: -180, max: 180, step: 5, value: Number(cfg.theta1 ?? 30), unit: "°", fmt });
  const t2 = slider({ name: "theta2", label: "\\theta_2", min: -180, max: 180, step: 5, value: Number(cfg.theta2 ?? 60), unit: "°", fmt });
  const svg = s("svg", { viewBox: "-2.3 -2.3 4.6 4.6", class: "plane", role: "img" });
  const table = el("div", { class: "matrices" });
  root.replaceChildren(el("div", { class: "widget-controls" }, t1.el, t2.el), el("div", { class: "widget-body" }, svg, table));
  const get = latest((b) => api("/api/lessons/widgets/geometry", { method: "POST", body: b }));
  const P = (p) => [p[0], -p[1]];
  const line = (a, b, c, wdt = 0.05, dash = "") => s("line", { x1: P(a)[0], y1: P(a)[1], x2: P(b)[0], y2: P(b)[1], stroke: c, "stroke-width": wdt, "stroke-linecap": "round", "stroke-dasharray": dash });
  const vec = (a, b, c, label, off = 0) => {
    const g = s("g");
    let [x1, y1] = P(a), [x2, y2] = P(b);
    const dx = x2 - x1, dy = y2 - y1, len = Math.hypot(dx, dy);
    if (len > 1e-9 && off) { // draw side by side: the lecture arm's vectors are collinear
      const nx = -dy / len * off, ny = dx / len * off;
      x1 += nx; x2 += nx; y1 += ny; y2 += ny;
    }
    g.append(s("line", { x1, y1, x2, y2, stroke: c, "stroke-width": 0.035 }));
    if (len > 0.05) {
      const ux = dx / len, uy = dy / len, hs = 0.12;
      g.append(s("polygon", { points: `${x2},${y2} ${x2 - ux * hs - uy * hs * 0.5},${y2 - uy * hs + ux * hs * 0.5} ${x2 - ux * hs + uy * hs * 0.5},${y2 - uy * hs - ux * hs * 0.5}`, fill: c }));
    }
    g.append(s("text", { x: (x1 + x2) / 2 + (off < 0 ? -0.5 : 0.08), y: (y1 + y2) / 2, fill: c, "font-size": 0.17, "font-weight": 700, text: label, class: "vlabel" }));
    return g;
  };
  const update = async () => {
    const q = [t1.value, t2.value].map((x) => (x * Math.PI) / 180);
    let d;
    try {
      d = await get({ robot: cfg.robot || "lecture-2link", q });
    } catch (exc) {
      table.replaceChildren(el("p", { class: "error-line", text: exc.message }));
      return;
    }
    if (!d) return;
    svg.replaceChildren();
    for (let x = -2; x <= 2; x += 0.5) {
      svg.append(line([x, -2.2], [x, 2.2], "#e3e7ec", 0.01), line([-2.2, x], [2.2, x], "#e3e7ec", 0.01));
    }
    const O = d.origins;
    svg.append(line(O[0], O[1], "#aeb7c2", 0.09), line(O[1], O[2], "#aeb7c2", 0.09));
    d.axes.forEach((A, i) => {
      const o = O[i];
      svg.append(line(o, [o[0] + 0.35 * A[0][0], o[1] + 0.35 * A[1][0]], "#d62728", 0.025));
      svg.append(line(o, [o[0] + 0.35 * A[0][1], o[1] + 0.35 * A[1][1]], "#2ca02c", 0.025));
      const [tx, ty] = P(o);
      svg.append(s("text", { x: tx - 0.2, y: ty + 0.22, "font-size": 0.16, text: `{${i}}` }));
    });
    const l2 = d.links[1];
    const C2 = l2.com_world, C1 = d.links[0].com_world;
    for (const C of [C1, C2]) {
      const [cx, cy] = P(C);
      svg.append(s("circle", { cx, cy, r: 0.07, fill: "#222" }));
    }
    svg.append(vec(O[1], O[2], COLORS.inertial, "¹u₂", 0.14));
    svg.append(vec(O[2], C2, COLORS.coriolis, "²uC₂", 0.14));
    svg.append(vec(O[1], C2, COLORS.tool, "¹uC₂", -0.14));
    declutter(svg);
    const rows = [
      ["{}^1\\vec u_2", l2.u_next, "{1}"],
      ["{}^2\\vec u_{C_2}", l2.u_c, "{2}"],
      ["{}^1\\vec u_{C_2} = {}^1\\vec u_2 + {}^1_2R\\,{}^2\\vec u_{C_2}", l2.u_c_in_prev, "{1}"],
      ["{}^2_1R\\,{}^1\\vec u_{C_2}", l2.rotated, "{2}"],
    ];
    table.replaceChildren(...rows.map(([lab, v, fr]) => cellValue(tex(el("div", { class: "matrix-block", "data-vector": lab }),
      `${lab} = ${texVec(v, lang)}\\,\\mathrm{m}\\quad\\text{in } \\{${fr.slice(1, -1)}\\}`, { display: true }), v)));
    const differs = Math.hypot(...l2.rotated.map((x, k) => x - l2.u_c[k])) > 1e-9;
    table.append(tex(el("p", { class: differs ? "warn-line" : "hint" }),
      differs ? "{}^2_1R\\,{}^1\\vec u_{C_2} \\neq {}^2\\vec u_{C_2}" : "{}^2_1R\\,{}^1\\vec u_{C_2} = {}^2\\vec u_{C_2}"));
  };
  t1.input.addEventListener("input", update);
  t2.input.addEventListener("input", update);
  update();
}
