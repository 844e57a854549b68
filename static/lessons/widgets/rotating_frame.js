// Lesson 2: a point q in the rotating frame B — relative velocity v, Coriolis 2ω×v, centripetal ω×(ω×q),
// Euler ω̇×q and the moving origin, animated frame by frame (plain kinematics, no server call).

import { fmt as fmtNumber } from "/static/js/format.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

import { cellValue, slider } from "./common.js";
import { EYE, V3, frameItems, view3d } from "./view3d.js";

export function rotatingFrame(root, cfg, { lang, notation }) {
  const COLORS = notation.COLOURS;
  const fmt = (v, d = 3) => fmtNumber(v, d, lang);
  const L = lang === "de"
    ? { play: "Start", pause: "Pause", origin: "Ursprung von B bewegt sich (Kreisbahn)", vel: "Relativgeschw. v", cor: "Coriolis 2ω×v", cen: "Zentripetal ω×(ω×q)", eul: "Euler ω̇×q", org: "Ursprung", tot: "Summe", trail: "Bahn in A", fig: "Punkt q im rotierenden System B" }
    : { play: "Play", pause: "Pause", origin: "origin of B moves (on a circle)", vel: "relative velocity v", cor: "Coriolis 2ω×v", cen: "centripetal ω×(ω×q)", eul: "Euler ω̇×q", org: "origin", tot: "total", trail: "path in A", fig: "point q in the rotating frame B" };
  const w = slider({ name: "omega", label: "{}^A\\omega_B", min: -3, max: 3, step: 0.1, value: Number(cfg.omega ?? 1.5), unit: "rad/s", fmt });
  const wd = slider({ name: "omegad", label: "{}^A\\dot\\omega_B", min: -2, max: 2, step: 0.1, value: Number(cfg.omegad ?? 0), unit: "rad/s²", fmt });
  const v = slider({ name: "v", label: "|{}^B\\vec v_q|", min: 0, max: 1, step: 0.05, value: Number(cfg.v ?? 0.4), unit: "m/s", fmt });
  const moving = el("input", { type: "checkbox", "data-param": "moving" });
  moving.checked = cfg.moving === "1";
  const play = el("button", { type: "button", class: "btn", text: L.pause });
  const controls = el("div", { class: "widget-controls" }, w.el, wd.el, v.el, el("label", { class: "check" }, moving, el("span", { text: L.origin })), play);
  const view = view3d({ width: 580, height: 440, scale: 185, center: [0, 0, 0.3], lang, label: L.fig });
  const read = el("table", { class: "widget-table" });
  const legend = el("div", { class: "legend legend-col" });
  const C = { vel: COLORS.gravity, cor: COLORS.coriolis, cen: COLORS.inertial, eul: COLORS.friction, org: COLORS.tool, tot: COLORS.total };
  for (const k of ["vel", "cor", "cen", "eul", "org", "tot"]) {
    legend.append(el("span", { "data-legend": k }, el("i", { class: "swatch", style: `--part:${C[k]}` }), ` ${L[k]}`));
  }
  legend.append(el("span", {}, el("i", { class: "swatch line", style: "--part:#9aa4b1" }), ` ${L.trail}`));
  root.replaceChildren(controls, el("div", { class: "widget-body" }, view.el, el("div", { class: "widget-side" }, legend)), read);
  // state: angle φ of B about z_A, ω(t) (ω̇ ≠ 0 speeds it up until |ω| = 3 rad/s, then ω̇ turns round),
  // q at ᴮq = (r, 0, zq) sliding back and forth along x_B
  let t = 0, phi = 0, om = w.value, omd = wd.value, r = 0.3, dir = 1, running = true, last = null;
  const zq = 0.35, trail = [];
  const R0 = 0.45, Om = 0.7, acc = 0.24, vel = 0.9, cap = 1.0;
  play.addEventListener("click", () => {
    running = !running;
    play.textContent = running ? L.pause : L.play;
    if (running) requestAnimationFrame(frame);
  });
  const state = () => {
    const c = Math.cos(phi), sn = Math.sin(phi);
    const R = [[c, -sn, 0], [sn, c, 0], [0, 0, 1]];
    const O = moving.checked ? [R0 * Math.cos(Om * t) - R0, R0 * Math.sin(Om * t), 0] : [0, 0, 0];
    const a0 = moving.checked ? [-Om * Om * R0 * Math.cos(Om * t), -Om * Om * R0 * Math.sin(Om * t), 0] : [0, 0, 0];
    const vb = dir * v.value;
    const Rq = [c * r, sn * r, zq], Rv = [c * vb, sn * vb, 0];
    const wv = [0, 0, om], wdv = [0, 0, omd];
    const coriolis = V3.mul(V3.cross(wv, Rv), 2);
    const centripetal = V3.cross(wv, V3.cross(wv, Rq));
    const euler = V3.cross(wdv, Rq);
    const total = V3.add(V3.add(a0, euler), V3.add(coriolis, centripetal));
    return { R, O, q: V3.add(O, Rq), Rv, wv, terms: { velocity: Rv, coriolis, centripetal, euler, origin: a0, total, omega: om } };
  };
  let st = state();
  const scene = () => {
    const { R, O, q, terms } = st;
    const items = [];
    // A: fixed, with a faint disc in its x-y plane
    items.push(...frameItems([0, 0, 0], EYE, 1.25, "A", { faint: true, color: "#6b7686" }));
    const ring = [];
    for (let k = 0; k <= 60; k++) ring.push([1.2 * Math.cos((k / 60) * 2 * Math.PI), 1.2 * Math.sin((k / 60) * 2 * Math.PI), 0]);
    items.push({ path: ring, color: "#c5ccd5", width: 1 });
    // B: a translucent platform in its x-y plane, its axes, ω along z_B
    const P = (x, y, zz = 0) => V3.add(O, [R[0][0] * x + R[0][1] * y, R[1][0] * x + R[1][1] * y, zz]);
    items.push({ poly: [P(-0.5, -0.5), P(1.1, -0.5), P(1.1, 0.5), P(-0.5, 0.5)], fill: "rgba(15,94,99,0.07)", stroke: "rgba(15,94,99,0.35)", lift: -5 });
    items.push(...frameItems(O, R, 0.6, "B", { color: "#0f5e63" }));
    const wTip = V3.add(O, [0, 0, (0.75 + 0.2 * Math.abs(terms.omega)) * (terms.omega < 0 ? -1 : 1)]);
    items.push({ arrow: [O, wTip], color: "#5b3b8c", width: 3.2 });
    items.push({ text: wTip, label: "ω", color: "#5b3b8c", size: 15, dx: 6, dy: 4 });
    // q's line in B (where it slides), its stem down to B's plane, its path in A
    items.push({ line: [P(0.15, 0, zq), P(1.0, 0, zq)], color: "#0f5e63", dash: "5 4", width: 1.2 });
    items.push({ line: [P(r, 0, 0), q], color: "#9aa4b1", dash: "2 3", width: 1 });
    if (trail.length > 1) items.push({ path: trail, color: "#9aa4b1", width: 1.2 });
    // the vectors at q
    const vecs = [["velocity", C.vel, vel, "v"], ["coriolis", C.cor, acc, ""], ["centripetal", C.cen, acc, ""], ["euler", C.eul, acc, ""], ["origin", C.org, acc, ""], ["total", C.tot, acc, "a"]];
    for (const [key, color, k, lab] of vecs) {
      if (key === "origin" && !moving.checked) continue;
      const d = V3.scaled(terms[key], k, cap);
      if (V3.norm(d) < 1e-3) continue;
      // v (a velocity, thin) on top: it is often collinear with the centripetal term
      const vLike = key === "velocity";
      items.push({ arrow: [q, V3.add(q, d)], color, width: vLike ? 1.7 : key === "total" ? 2.8 : 2.4, lift: vLike ? 0.015 : 0.01 });
      if (lab) items.push({ text: V3.add(q, d), label: lab, color, size: 13 });
    }
    items.push({ dot: q, r: 6.5, color: "#d62728", lift: 0.02 });
    items.push({ text: q, label: "q", color: "#d62728", dx: -14, dy: -8, size: 14 });
    items.push({ dot: O, r: 3.5, color: "#0f5e63" });
    return items;
  };
  const table = (terms) => {
    const v3 = (x, u) => `(${fmt(x[0], 2)}; ${fmt(x[1], 2)}; ${fmt(x[2], 2)}) ${u}`;
    const rows = [
      ["{}^A\\omega_B", terms.omega, `${fmt(terms.omega, 2)} rad/s`],
      ["{}^A_BR\\,{}^B\\vec v_q", terms.velocity, v3(terms.velocity, "m/s")],
      ["2\\,{}^A\\vec\\omega_B\\times{}^A_BR\\,{}^B\\vec v_q", terms.coriolis],
      ["{}^A\\vec\\omega_B\\times({}^A\\vec\\omega_B\\times{}^A_BR\\,{}^B\\vec q)", terms.centripetal],
      ["{}^A\\dot{\\vec\\omega}_B\\times{}^A_BR\\,{}^B\\vec q", terms.euler],
      ["{}^A\\dot{\\vec v}_{O_B}", terms.origin],
      ["{}^A\\dot{\\vec v}_q", terms.total],
    ];
    read.replaceChildren(...rows.map(([lab, vec, text]) => el("tr", {}, tex(el("th"), lab),
      cellValue(el("td", { class: "num", text: text ?? v3(vec, "m/s²") }), vec))));
  };
  let tick = 0;
  function frame(now) {
    if (!root.isConnected) return;
    const dt = last === null ? 0 : Math.min(0.05, (now - last) / 1000);
    last = now;
    if (running) {
      t += dt;
      om += omd * dt;
      if (Math.abs(om) > 3) { om = Math.sign(om) * 3; omd = -omd; }
      phi += om * dt;
      r += dir * v.value * dt;
      if (r > 1.0) { r = 1.0; dir = -1; }
      if (r < 0.15) { r = 0.15; dir = 1; }
    }
    st = state();
    trail.push(st.q);
    if (trail.length > 420) trail.shift();
    view.redraw();
    if (tick++ % 6 === 0) table(st.terms);
    if (running) requestAnimationFrame(frame);
    else last = null;
  }
  view.setScene(scene);
  const changed = () => {
    om = w.value;
    omd = wd.value;
    trail.length = 0;
    if (!running) frame(performance.now());
  };
  for (const inp of [w.input, wd.input, v.input, moving]) inp.addEventListener("input", changed);
  requestAnimationFrame(frame);
}
