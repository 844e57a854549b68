// Lesson 8: the mass matrix M(θ), its eigenvalues > 0 and e_kin = ½θ̇ᵀMθ̇ as an ellipse
// (from /api/lessons/widgets/mass-matrix).

import { fmt as fmtNumber, texNumber } from "/static/js/format.js";
import { api } from "/static/js/api.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

import { cellValue, latest, s, slider, texMatrix } from "./common.js";

export function massMatrixWidget(root, cfg, { lang, notation }) {
  const COLORS = notation.COLOURS;
  const fmt = (v, d = 3) => fmtNumber(v, d, lang);
  const t2 = slider({ name: "theta2", label: "\\theta_2", min: -180, max: 180, step: 5, value: Number(cfg.theta2 ?? 45), unit: "°", fmt });
  const d1 = slider({ name: "dtheta1", label: "\\dot\\theta_1", min: -3, max: 3, step: 0.1, value: Number(cfg.dtheta1 ?? 1), unit: "rad/s", fmt });
  const d2 = slider({ name: "dtheta2", label: "\\dot\\theta_2", min: -3, max: 3, step: 0.1, value: Number(cfg.dtheta2 ?? -0.5), unit: "rad/s", fmt });
  const svg = s("svg", { viewBox: "-3.3 -3.3 6.6 6.6", class: "plane", role: "img" });
  const out = el("div", { class: "matrices" });
  root.replaceChildren(el("div", { class: "widget-controls" }, t2.el, d1.el, d2.el), el("div", { class: "widget-body" }, svg, out));
  const get = latest((b) => api("/api/lessons/widgets/mass-matrix", { method: "POST", body: b }));
  const update = async () => {
    const qd = [d1.value, d2.value];
    let d;
    try {
      d = await get({ robot: "lecture-2link", q: [0, (t2.value * Math.PI) / 180], qd });
    } catch (exc) {
      out.replaceChildren(el("p", { class: "error-line", text: exc.message }));
      return;
    }
    if (!d) return;
    svg.replaceChildren();
    // level set θ̇ᵀMθ̇ = 2 e_kin: semi-axes √(2e/λ) along the eigenvectors; the view fits the ellipse
    const ek = Math.max(d.e_kin, 1e-9);
    const [l1, l2] = d.eigenvalues, V = d.eigenvectors;
    const R = Math.max(3, 1.12 * Math.sqrt((2 * ek) / Math.min(l1, l2)));
    const fs = R / 13;
    svg.setAttribute("viewBox", `${-R} ${-R} ${2 * R} ${2 * R}`);
    const step = R > 12 ? 5 : R > 6 ? 2 : 1;
    for (let x = -Math.floor(R / step) * step; x <= R; x += step) {
      svg.append(s("line", { x1: x, y1: -R, x2: x, y2: R, stroke: x ? "#e3e7ec" : "#aeb7c2", "stroke-width": R / 160 }));
      svg.append(s("line", { x1: -R, y1: x, x2: R, y2: x, stroke: x ? "#e3e7ec" : "#aeb7c2", "stroke-width": R / 160 }));
    }
    svg.append(s("text", { x: R * 0.82, y: -fs * 0.4, "font-size": fs, text: "θ̇₁" }), s("text", { x: fs * 0.4, y: -R * 0.88, "font-size": fs, text: "θ̇₂" }));
    const pts = [];
    for (let k = 0; k <= 96; k++) {
      const a = (2 * Math.PI * k) / 96;
      const u1 = Math.sqrt((2 * ek) / l1) * Math.cos(a), u2 = Math.sqrt((2 * ek) / l2) * Math.sin(a);
      const x = V[0][0] * u1 + V[0][1] * u2, y = V[1][0] * u1 + V[1][1] * u2;
      pts.push(`${x},${-y}`);
    }
    svg.append(s("polygon", { points: pts.join(" "), fill: COLORS.inertial, "fill-opacity": 0.12, stroke: COLORS.inertial, "stroke-width": R / 75 }));
    svg.append(s("circle", { cx: qd[0], cy: -qd[1], r: R / 34, fill: COLORS.friction }));
    const M = d.M;
    out.replaceChildren(
      cellValue(tex(el("div", { class: "matrix-block", "data-matrix": "M" }), `M(\\vec\\theta) = ${texMatrix(M, lang)}\\,\\mathrm{kg\\,m^2}`, { display: true }), M),
      cellValue(tex(el("div", { class: "matrix-block", "data-vector": "eig" }), `\\lambda_{1,2} = ${texNumber(l1, 3, lang)},\\; ${texNumber(l2, 3, lang)} > 0`, { display: true }), d.eigenvalues),
      cellValue(tex(el("div", { class: "matrix-block", "data-vector": "ekin" }), `e_{kin} = \\tfrac12\\,\\dot{\\vec\\theta}^T M\\,\\dot{\\vec\\theta} = ${texNumber(d.e_kin, 3, lang)}\\,\\mathrm{J}`, { display: true }), d.e_kin),
    );
  };
  for (const x of [t2, d1, d2]) x.input.addEventListener("input", update);
  update();
}
