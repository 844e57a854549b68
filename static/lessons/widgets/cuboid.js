// Lesson 3: the lecture's cuboid — ᴬI, ᶜI, Steiner, principal axes and the equivalent inertia ellipsoid
// (numbers from /api/lessons/widgets/cuboid, i.e. app.dynamics).

import { fmt as fmtNumber, texNumber } from "/static/js/format.js";
import { api } from "/static/js/api.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

import { cellValue, latest, slider, texMatrix } from "./common.js";
import { EYE, V3, frameItems, view3d } from "./view3d.js";

export function cuboidWidget(root, cfg, { lang, notation }) {
  const COLORS = notation.COLOURS;
  const fmt = (v, d = 3) => fmtNumber(v, d, lang);
  const L = lang === "de"
    ? { pa: "Hauptachsen von ᴬI (durch A)", pc: "Hauptachsen von ᶜI (durch C)", ell: "Trägheitsellipsoid (gleiche m und ᶜI)", fig: "Quader mit Hauptachsen und Trägheitsellipsoid", semi: "Halbachsen" }
    : { pa: "principal axes of ᴬI (through A)", pc: "principal axes of ᶜI (through C)", ell: "inertia ellipsoid (same m and ᶜI)", fig: "cuboid with principal axes and inertia ellipsoid", semi: "semi-axes" };
  const sl = [
    slider({ name: "w", label: "w", min: 0.1, max: 3, step: 0.1, value: Number(cfg.w ?? 1), unit: "m", fmt }),
    slider({ name: "l", label: "l", min: 0.1, max: 3, step: 0.1, value: Number(cfg.l ?? 2), unit: "m", fmt }),
    slider({ name: "h", label: "h", min: 0.1, max: 3, step: 0.1, value: Number(cfg.h ?? 3), unit: "m", fmt }),
    slider({ name: "m", label: "m", min: 1, max: 20, step: 1, value: Number(cfg.m ?? 12), unit: "kg", fmt }),
  ];
  const COL = { pa: COLORS.coriolis, pc: COLORS.tool, ell: "#0f5e63" };
  const toggle = (key, on) => {
    const box = el("input", { type: "checkbox", "data-param": key });
    box.checked = on;
    return { box, el: el("label", { class: "check" }, box, el("i", { class: "swatch", style: `--part:${COL[key]}` }), el("span", { text: L[key] })) };
  };
  const showA = toggle("pa", cfg.principal_a !== "0");
  const showC = toggle("pc", cfg.principal_c === "1");
  const showE = toggle("ell", cfg.ellipsoid !== "0");
  const view = view3d({ width: 440, height: 400, scale: 60, az: 0.75, el: 0.38, lang, label: L.fig });
  const mats = el("div", { class: "matrices" });
  const legend = el("div", { class: "legend legend-col" },
    showA.el, showC.el, showE.el);
  root.replaceChildren(el("div", { class: "widget-controls" }, ...sl.map((x) => x.el)),
    el("div", { class: "widget-body" }, el("div", { class: "view-col" }, view.el, legend), mats));
  const get = latest((b) => api("/api/lessons/widgets/cuboid", { method: "POST", body: b }));
  const matBlock = (key, label, M, note = "") => {
    const box = el("div", { class: "matrix-block", "data-matrix": key });
    cellValue(box, M);
    // a long label goes on its own line, the matrix below it (keeps the block narrow)
    const src = label.length > 40
      ? `\\begin{aligned}&${label}\\\\&\\quad= ${texMatrix(M, lang, 2)}\\,\\mathrm{kg\\,m^2}\\end{aligned}`
      : `${label} = ${texMatrix(M, lang, 2)}\\,\\mathrm{kg\\,m^2}`;
    box.append(tex(el("div"), src, { display: true }));
    if (note) box.append(el("p", { class: "hint", text: note }));
    return box;
  };
  let d = null;
  const scene = () => {
    if (!d) return [];
    const [w, l, hh] = sl.slice(0, 3).map((x) => x.value);
    const big = Math.max(w, l, hh);
    const items = [];
    const corners = [[0, 0, 0], [w, 0, 0], [w, l, 0], [0, l, 0], [0, 0, hh], [w, 0, hh], [w, l, hh], [0, l, hh]];
    for (const f of [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [3, 2, 6, 7], [0, 3, 7, 4], [1, 2, 6, 5]]) {
      items.push({ poly: f.map((i) => corners[i]), fill: "rgba(15,94,99,0.07)" });
    }
    for (const [a, b] of [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]]) {
      items.push({ line: [corners[a], corners[b]], color: "#0f5e63", width: 1.3, opacity: 0.85 });
    }
    const c = d.u_c;
    items.push(...frameItems([0, 0, 0], EYE, Math.max(0.6, 0.4 * big), "A"));
    items.push(...frameItems(c, EYE, Math.max(0.35, 0.18 * big), "C", { faint: true, color: "#7a8494" }));
    const axisLines = (o, R, len, color, tag, dash) => {
      for (let j = 0; j < 3; j++) {
        const e = [R[0][j], R[1][j], R[2][j]];
        const a = V3.add(o, V3.mul(e, -len * 0.35)), b = V3.add(o, V3.mul(e, len));
        items.push({ line: [a, b], color, width: 2.4, ...(dash ? { dash } : {}) });
        items.push({ text: b, label: `${j + 1}`, sub: tag, color, size: 13.5 });
      }
    };
    if (showA.box.checked) axisLines([0, 0, 0], d.principal_corner.axes, 0.9 * big, COL.pa, "A", null);
    if (showC.box.checked) axisLines(c, d.principal_center.axes, 0.75 * big, COL.pc, "C", "6 3");
    if (showE.box.checked && d.ellipsoid) {
      const { semi_axes: a, axes: R } = d.ellipsoid;
      const col = (j) => [R[0][j], R[1][j], R[2][j]];
      // the silhouette (faint fill) and the three principal ellipses (wireframe)
      const M = [0, 1, 2].map((i) => [0, 1, 2].map((k) => a.reduce((acc, ak, j) => acc + R[i][j] * ak * ak * R[k][j], 0)));
      items.push({ ellipse: { c, M }, fill: "rgba(15,94,99,0.10)", lift: -0.02 });
      for (const [i, j] of [[0, 1], [1, 2], [0, 2]]) {
        const ring = [];
        for (let k = 0; k <= 64; k++) {
          const t = (k / 64) * 2 * Math.PI;
          ring.push(V3.add(c, V3.add(V3.mul(col(i), a[i] * Math.cos(t)), V3.mul(col(j), a[j] * Math.sin(t)))));
        }
        items.push({ path: ring, color: COL.ell, width: 1.8 });
      }
    }
    items.push({ dot: [0, 0, 0], r: 4, color: "#222" }, { text: [0, 0, 0], label: "A", color: "#222", dx: 7, dy: 17, size: 14 });
    items.push({ dot: c, r: 4, color: "#222" }, { text: c, label: "C", color: "#222", dx: 7, dy: 15, size: 14 });
    return items;
  };
  view.setScene(scene);
  for (const t of [showA.box, showC.box, showE.box]) t.addEventListener("change", () => view.redraw());
  const update = async () => {
    const [w, l, hh, m] = sl.map((x) => x.value);
    let res;
    try {
      res = await get({ m, w, l, h: hh });
    } catch (exc) {
      mats.replaceChildren(el("p", { class: "error-line", text: exc.message }));
      return;
    }
    if (!res) return;
    d = res;
    const big = Math.max(w, l, hh);
    view.setCenter(d.u_c, 172 / big);
    // matrices
    const pm = d.principal_corner.moments;
    const ea = d.ellipsoid.semi_axes;
    mats.replaceChildren(
      matBlock("I_corner", "{}^A I", d.I_corner),
      matBlock("I_center", "{}^C I", d.I_center),
      matBlock("steiner_term", "m\\,({}^A\\vec u_C^T\\,{}^A\\vec u_C\\,E_3 - {}^A\\vec u_C\\,{}^A\\vec u_C^T)", d.steiner_term),
      cellValue(tex(el("div", { class: "matrix-block", "data-matrix": "principal" }),
        `{}^A I:\\; I_1, I_2, I_3 = ${pm.map((x) => texNumber(x, 2, lang)).join(",\\; ")}\\;\\mathrm{kg\\,m^2}`, { display: true }), pm),
      cellValue(tex(el("div", { class: "matrix-block", "data-vector": "ellipsoid" }),
        `\\begin{aligned}&\\text{${L.semi}}\\; a_k = \\sqrt{\\tfrac{5}{2m}\\,(\\operatorname{tr}{}^C I-2\\,{}^C I_k)}\\\\&\\quad= ${ea.map((x) => texNumber(x, 2, lang)).join(",\\; ")}\\,\\mathrm{m}\\end{aligned}`, { display: true }), ea),
    );
  };
  for (const x of sl) x.input.addEventListener("input", update);
  update();
}
