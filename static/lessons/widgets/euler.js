// Lesson 5: Euler's equation — ω, L = ᶜIω and the gyroscopic moment ω × ᶜIω (from /api/lessons/widgets/cuboid).

import { fmt as fmtNumber, texNumber } from "/static/js/format.js";
import { api } from "/static/js/api.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

import { arrow, cellValue, iso, latest, s, slider, texVec } from "./common.js";

export function eulerWidget(root, cfg, { lang, notation }) {
  const COLORS = notation.COLOURS;
  const fmt = (v, d = 3) => fmtNumber(v, d, lang);
  const mag = slider({ name: "omega", label: "|\\vec\\omega|", min: 0, max: 5, step: 0.1, value: Number(cfg.omega ?? 2), unit: "rad/s", fmt });
  const az = slider({ name: "azimuth", label: "\\alpha", min: 0, max: 360, step: 5, value: Number(cfg.azimuth ?? 30), unit: "°", fmt });
  const elev = slider({ name: "elevation", label: "\\beta", min: -90, max: 90, step: 5, value: Number(cfg.elevation ?? 35), unit: "°", fmt });
  const presets = el("div", { class: "presets" });
  for (const [name, a, b] of [["x", 0, 0], ["y", 90, 0], ["z", 0, 90], ["x+y+z", 45, 35]]) {
    const btn = el("button", { type: "button", class: "btn ghost", text: `ω ∥ ${name}` });
    btn.addEventListener("click", () => { az.input.value = a; elev.input.value = b; az.input.dispatchEvent(new Event("input")); elev.input.dispatchEvent(new Event("input")); });
    presets.append(btn);
  }
  const svg = s("svg", { viewBox: "0 0 420 340", class: "iso", role: "img" });
  const out = el("div", { class: "matrices" });
  root.replaceChildren(el("div", { class: "widget-controls" }, mag.el, az.el, elev.el, presets), el("div", { class: "widget-body" }, svg, out));
  const get = latest((b) => api("/api/lessons/widgets/cuboid", { method: "POST", body: b }));
  const dims = { m: Number(cfg.m ?? 12), w: Number(cfg.w ?? 1), l: Number(cfg.l ?? 2), h: Number(cfg.h ?? 0.5) };
  const update = async () => {
    const a = (az.value * Math.PI) / 180, b = (elev.value * Math.PI) / 180;
    const omega = [Math.cos(b) * Math.cos(a), Math.cos(b) * Math.sin(a), Math.sin(b)].map((x) => x * mag.value);
    let d;
    try {
      d = await get({ ...dims, omega, omegad: [0, 0, 0] });
    } catch (exc) {
      out.replaceChildren(el("p", { class: "error-line", text: exc.message }));
      return;
    }
    if (!d) return;
    const e = d.euler;
    const k = 95 / Math.max(dims.w, dims.l, dims.h);
    const P = (p) => iso(p, k, 210, 175);
    svg.replaceChildren();
    const hw = dims.w / 2, hl = dims.l / 2, hh = dims.h / 2;
    const c = [[-hw, -hl, -hh], [hw, -hl, -hh], [hw, hl, -hh], [-hw, hl, -hh], [-hw, -hl, hh], [hw, -hl, hh], [hw, hl, hh], [-hw, hl, hh]];
    for (const f of [[4, 5, 6, 7], [1, 2, 6, 5], [3, 2, 6, 7]]) {
      svg.append(s("polygon", { points: f.map((i) => P(c[i]).join(",")).join(" "), fill: "rgba(15,94,99,0.10)", stroke: "#0f5e63", "stroke-width": 1.2 }));
    }
    const [ox, oy] = P([0, 0, 0]);
    const norm = (v) => Math.hypot(...v) || 1;
    const draw = (v, color, label, len) => {
      const n = norm(v);
      const [x2, y2] = P(v.map((t) => (t / n) * len));
      svg.append(arrow(ox, oy, x2, y2, color, 3, label));
    };
    const span = Math.max(dims.w, dims.l, dims.h) * 1.05;
    if (mag.value > 0) {
      draw(e.omega, COLORS.total, "ω", span);
      draw(e.I_omega, COLORS.inertial, "L = ᶜI ω", span * 0.9);
      const nn = norm(e.n_c);
      if (nn > 1e-9) draw(e.n_c, COLORS.coriolis, "n_C", span * Math.min(1, 0.3 + nn / (nn + 20)));
    }
    const deg = (e.angle_to_L * 180) / Math.PI;
    out.replaceChildren(
      cellValue(tex(el("div", { class: "matrix-block", "data-vector": "omega" }), `\\vec\\omega = ${texVec(e.omega, lang, 2)}\\,\\mathrm{rad/s}`, { display: true }), e.omega),
      cellValue(tex(el("div", { class: "matrix-block", "data-vector": "L" }), `{}^C I\\,\\vec\\omega = ${texVec(e.I_omega, lang, 2)}\\,\\mathrm{kg\\,m^2/s}`, { display: true }), e.I_omega),
      cellValue(tex(el("div", { class: "matrix-block", "data-vector": "n_c" }), `\\vec n_C = \\vec\\omega\\times{}^C I\\,\\vec\\omega = ${texVec(e.n_c, lang, 2)}\\,\\mathrm{N\\,m}`, { display: true }), e.n_c),
      cellValue(tex(el("p", { class: "hint" }), `\\angle(\\vec\\omega, {}^C I\\vec\\omega) = ${texNumber(deg, 1, lang)}^\\circ`), deg),
    );
  };
  for (const x of [mag, az, elev]) x.input.addEventListener("input", update);
  update();
}
