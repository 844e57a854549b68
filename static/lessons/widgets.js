// The lessons' interactive figures. Each <div class="widget" data-widget="…" data-config="{…}"> gets
// its controls and drawing here; the numbers come from /api/lessons/widgets/* (app.dynamics), except
// for the rotating-frame animation, which is plain kinematics drawn frame by frame.
//
// Hooks for tests: every number cell has data-value (full precision, SI); sliders are
// input[type=range][data-param="<name>"].

const SVG = "http://www.w3.org/2000/svg";
const COLORS = { total: "#222222", inertial: "#1f77b4", coriolis: "#ff7f0e", gravity: "#2ca02c", friction: "#d62728", tool: "#9467bd" };

function h(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k === "html") e.innerHTML = v;
    else e.setAttribute(k, v);
  }
  for (const c of kids) if (c != null) e.append(c);
  return e;
}

function s(tag, attrs = {}, ...kids) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of kids) if (c != null) e.append(c);
  return e;
}

function tex(el, source, display = false) {
  if (window.katex) {
    try {
      window.katex.render(source, el, { throwOnError: false, displayMode: display });
      return el;
    } catch {
      /* text below */
    }
  }
  el.textContent = source;
  return el;
}

function makeFmt(lang) {
  return (v, d = 3) => {
    if (!Number.isFinite(v)) return String(v);
    let t = Math.abs(v) < 0.5 * 10 ** -d ? (0).toFixed(d) : v.toFixed(d);
    if (/^-0\.?0*$/.test(t)) t = t.slice(1);
    t = t.replace("-", "\u2212");
    return lang === "de" ? t.replace(".", ",") : t;
  };
}

function texNum(v, lang, d = 3) {
  let t = Math.abs(v) < 0.5 * 10 ** -d ? (0).toFixed(d) : v.toFixed(d);
  if (/^-0\.?0*$/.test(t)) t = t.slice(1);
  return lang === "de" ? t.replace(".", "{,}") : t;
}

function texMatrix(M, lang, d = 3, env = "bmatrix") {
  const rows = M.map((r) => (Array.isArray(r) ? r : [r]).map((x) => texNum(x, lang, d)).join(" & "));
  return `\\begin{${env}}${rows.join(" \\\\ ")}\\end{${env}}`;
}

const texVec = (v, lang, d = 3) => texMatrix(v.map((x) => [x]), lang, d, "pmatrix");

function slider({ name, label, min, max, step, value, unit = "", fmt }) {
  const input = h("input", { type: "range", min, max, step, value: String(value), "data-param": name });
  const out = h("output", { class: "slider-value" });
  const show = () => {
    out.textContent = `${fmt(Number(input.value), step < 1 ? (step < 0.1 ? 2 : 1) : 0)}${unit ? ` ${unit}` : ""}`;
  };
  show();
  input.addEventListener("input", show);
  const lab = h("label", { class: "slider" }, tex(h("span", { class: "slider-label" }), label), input, out);
  return { el: lab, input, get value() { return Number(input.value); } };
}

/** fetch JSON, latest request wins (an older answer arriving late is dropped). */
function latest(fn) {
  let n = 0;
  return async (...args) => {
    const mine = ++n;
    const res = await fn(...args);
    return mine === n ? res : null;
  };
}

async function api(url, body) {
  const res = await fetch(url, body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  });
  const data = await res.json();
  if (!res.ok) throw new Error(typeof data.detail === "string" ? data.detail : `HTTP ${res.status}`);
  return data;
}

function arrow(x1, y1, x2, y2, color, width = 2.5, label = "") {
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

function cellValue(el, v) {
  el.dataset.value = Array.isArray(v) ? JSON.stringify(v) : String(v);
  return el;
}

// ---------------------------------------------------------------------------------------------------------
// a tiny 3-D view in SVG: orthographic, azimuth/elevation, drag / arrow keys / buttons to rotate.
// World z is up. A scene is a list of items in world coordinates (metres), drawn back to front:
//   { line: [a, b], color, width, dash, opacity }     { poly: [p…], fill, stroke, width }
//   { arrow: [a, b], color, width, label }            { dot: p, r, color }
//   { path: [p…], color, width, dash }  (split into segments, each depth-sorted)
//   { text: p, label, color, size, dx, dy }  (labels are drawn last, on top)
//   { ellipse: { c, M } }  (a projected ellipsoid's outline: centre c, 3×3 matrix M = R diag(a²) Rᵀ)

const V3 = {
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

function view3d({ width, height, scale, center = [0, 0, 0], az = 0.65, el = 0.42, lang, label = "" }) {
  const L = lang === "de"
    ? { left: "Ansicht nach links drehen", right: "Ansicht nach rechts drehen", up: "Ansicht kippen", reset: "Ansicht zurücksetzen", hint: "Ziehen oder Pfeiltasten: drehen" }
    : { left: "rotate view left", right: "rotate view right", up: "tilt view", reset: "reset view", hint: "drag or arrow keys: rotate" };
  const svg = s("svg", { viewBox: `0 0 ${width} ${height}`, class: "view3d", role: "img", tabindex: "0", "aria-label": `${label} (${L.hint})` });
  svg.style.width = `${width}px`;
  const home = { az, el };
  const st = { az, el };
  let scene = () => [];
  const btn = (text, title, fn) => {
    const b = h("button", { type: "button", class: "view-btn", title, "aria-label": title, text });
    b.addEventListener("click", () => { fn(); redraw(); });
    return b;
  };
  const clampEl = () => { st.el = Math.max(-1.45, Math.min(1.45, st.el)); };
  const bar = h("div", { class: "view-bar" },
    btn("⟲", L.left, () => { st.az -= Math.PI / 12; }),
    btn("⟳", L.right, () => { st.az += Math.PI / 12; }),
    btn("⤒", L.up, () => { st.el = st.el > 1.0 ? 0.0 : st.el + Math.PI / 12; clampEl(); }),
    btn(lang === "de" ? "Ansicht zurücksetzen" : "reset view", L.reset, () => { st.az = home.az; st.el = home.el; }),
    h("span", { class: "view-hint", text: L.hint }));
  bar.querySelector("button:last-of-type").classList.add("reset-view");
  const el_ = h("div", { class: "view3d-wrap" }, svg, bar);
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
function frameItems(o, R, len, name, { faint = false, color = null } = {}) {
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

const EYE = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];

// ---------------------------------------------------------------------------------------------------------
// 1. a point in a rotating frame (lesson 2): v, Coriolis 2ω×v, centripetal ω×(ω×q), Euler ω̇×q, moving origin

function rotatingFrame(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
  const L = lang === "de"
    ? { play: "Start", pause: "Pause", origin: "Ursprung von B bewegt sich (Kreisbahn)", vel: "Relativgeschw. v", cor: "Coriolis 2ω×v", cen: "Zentripetal ω×(ω×q)", eul: "Euler ω̇×q", org: "Ursprung", tot: "Summe", trail: "Bahn in A", fig: "Punkt q im rotierenden System B" }
    : { play: "Play", pause: "Pause", origin: "origin of B moves (on a circle)", vel: "relative velocity v", cor: "Coriolis 2ω×v", cen: "centripetal ω×(ω×q)", eul: "Euler ω̇×q", org: "origin", tot: "total", trail: "path in A", fig: "point q in the rotating frame B" };
  const w = slider({ name: "omega", label: "{}^A\\omega_B", min: -3, max: 3, step: 0.1, value: Number(cfg.omega ?? 1.5), unit: "rad/s", fmt });
  const wd = slider({ name: "omegad", label: "{}^A\\dot\\omega_B", min: -2, max: 2, step: 0.1, value: Number(cfg.omegad ?? 0), unit: "rad/s²", fmt });
  const v = slider({ name: "v", label: "|{}^B\\vec v_q|", min: 0, max: 1, step: 0.05, value: Number(cfg.v ?? 0.4), unit: "m/s", fmt });
  const moving = h("input", { type: "checkbox", "data-param": "moving" });
  moving.checked = cfg.moving === "1";
  const play = h("button", { type: "button", class: "btn", text: L.pause });
  const controls = h("div", { class: "widget-controls" }, w.el, wd.el, v.el, h("label", { class: "check" }, moving, h("span", { text: L.origin })), play);
  const view = view3d({ width: 580, height: 440, scale: 185, center: [0, 0, 0.3], lang, label: L.fig });
  const read = h("table", { class: "widget-table" });
  const legend = h("div", { class: "legend legend-col" });
  const C = { vel: COLORS.gravity, cor: COLORS.coriolis, cen: COLORS.inertial, eul: COLORS.friction, org: COLORS.tool, tot: COLORS.total };
  for (const k of ["vel", "cor", "cen", "eul", "org", "tot"]) {
    legend.append(h("span", { "data-legend": k }, h("i", { class: "swatch", style: `--part:${C[k]}` }), ` ${L[k]}`));
  }
  legend.append(h("span", {}, h("i", { class: "swatch line", style: "--part:#9aa4b1" }), ` ${L.trail}`));
  root.replaceChildren(controls, h("div", { class: "widget-body" }, view.el, h("div", { class: "widget-side" }, legend)), read);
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
    read.replaceChildren(...rows.map(([lab, vec, text]) => h("tr", {}, tex(h("th"), lab),
      cellValue(h("td", { class: "num", text: text ?? v3(vec, "m/s²") }), vec))));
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

// ---------------------------------------------------------------------------------------------------------
// 2. the lecture's cuboid (lesson 3): ᴬI, ᶜI, Steiner, principal axes, the equivalent inertia ellipsoid

function iso([x, y, z], k, cx, cy) {
  return [cx + (x - y) * 0.866 * k, cy + (x + y) * 0.5 * k - z * k];
}

function cuboidWidget(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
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
    const box = h("input", { type: "checkbox", "data-param": key });
    box.checked = on;
    return { box, el: h("label", { class: "check" }, box, h("i", { class: "swatch", style: `--part:${COL[key]}` }), h("span", { text: L[key] })) };
  };
  const showA = toggle("pa", cfg.principal_a !== "0");
  const showC = toggle("pc", cfg.principal_c === "1");
  const showE = toggle("ell", cfg.ellipsoid !== "0");
  const view = view3d({ width: 440, height: 400, scale: 60, az: 0.75, el: 0.38, lang, label: L.fig });
  const mats = h("div", { class: "matrices" });
  const legend = h("div", { class: "legend legend-col" },
    showA.el, showC.el, showE.el);
  root.replaceChildren(h("div", { class: "widget-controls" }, ...sl.map((x) => x.el)),
    h("div", { class: "widget-body" }, h("div", { class: "view-col" }, view.el, legend), mats));
  const get = latest((b) => api("/api/lessons/widgets/cuboid", b));
  const matBlock = (key, label, M, note = "") => {
    const box = h("div", { class: "matrix-block", "data-matrix": key });
    cellValue(box, M);
    // a long label goes on its own line, the matrix below it (keeps the block narrow)
    const src = label.length > 40
      ? `\\begin{aligned}&${label}\\\\&\\quad= ${texMatrix(M, lang, 2)}\\,\\mathrm{kg\\,m^2}\\end{aligned}`
      : `${label} = ${texMatrix(M, lang, 2)}\\,\\mathrm{kg\\,m^2}`;
    box.append(tex(h("div"), src, true));
    if (note) box.append(h("p", { class: "hint", text: note }));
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
      mats.replaceChildren(h("p", { class: "error-line", text: exc.message }));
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
      cellValue(tex(h("div", { class: "matrix-block", "data-matrix": "principal" }),
        `{}^A I:\\; I_1, I_2, I_3 = ${pm.map((x) => texNum(x, lang, 2)).join(",\\; ")}\\;\\mathrm{kg\\,m^2}`, true), pm),
      cellValue(tex(h("div", { class: "matrix-block", "data-vector": "ellipsoid" }),
        `\\begin{aligned}&\\text{${L.semi}}\\; a_k = \\sqrt{\\tfrac{5}{2m}\\,(\\operatorname{tr}{}^C I-2\\,{}^C I_k)}\\\\&\\quad= ${ea.map((x) => texNum(x, lang, 2)).join(",\\; ")}\\,\\mathrm{m}\\end{aligned}`, true), ea),
    );
  };
  for (const x of sl) x.input.addEventListener("input", update);
  update();
}

// ---------------------------------------------------------------------------------------------------------
// 3. neighbouring links (lesson 4): ⁱu_{i+1}, ⁱu_Ci and the warning

function geometryWidget(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
  const t1 = slider({ name: "theta1", label: "\\theta_1", min: -180, max: 180, step: 5, value: Number(cfg.theta1 ?? 30), unit: "°", fmt });
  const t2 = slider({ name: "theta2", label: "\\theta_2", min: -180, max: 180, step: 5, value: Number(cfg.theta2 ?? 60), unit: "°", fmt });
  const svg = s("svg", { viewBox: "-2.3 -2.3 4.6 4.6", class: "plane", role: "img" });
  const table = h("div", { class: "matrices" });
  root.replaceChildren(h("div", { class: "widget-controls" }, t1.el, t2.el), h("div", { class: "widget-body" }, svg, table));
  const get = latest((b) => api("/api/lessons/widgets/geometry", b));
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
    g.append(s("text", { x: (x1 + x2) / 2 + (off < 0 ? -0.5 : 0.08), y: (y1 + y2) / 2, fill: c, "font-size": 0.17, "font-weight": 700, text: label }));
    return g;
  };
  const update = async () => {
    const q = [t1.value, t2.value].map((x) => (x * Math.PI) / 180);
    let d;
    try {
      d = await get({ robot: cfg.robot || "lecture-2link", q });
    } catch (exc) {
      table.replaceChildren(h("p", { class: "error-line", text: exc.message }));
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
    svg.append(vec(O[2], C2, COLORS.coriolis, "²u_C2", 0.14));
    svg.append(vec(O[1], C2, COLORS.tool, "¹u_C2", -0.14));
    const rows = [
      ["{}^1\\vec u_2", l2.u_next, "{1}"],
      ["{}^2\\vec u_{C_2}", l2.u_c, "{2}"],
      ["{}^1\\vec u_{C_2} = {}^1\\vec u_2 + {}^1_2R\\,{}^2\\vec u_{C_2}", l2.u_c_in_prev, "{1}"],
      ["{}^2_1R\\,{}^1\\vec u_{C_2}", l2.rotated, "{2}"],
    ];
    table.replaceChildren(...rows.map(([lab, v, fr]) => cellValue(tex(h("div", { class: "matrix-block", "data-vector": lab }),
      `${lab} = ${texVec(v, lang)}\\,\\mathrm{m}\\quad\\text{in } \\{${fr.slice(1, -1)}\\}`, true), v)));
    const differs = Math.hypot(...l2.rotated.map((x, k) => x - l2.u_c[k])) > 1e-9;
    table.append(tex(h("p", { class: differs ? "warn-line" : "hint" }),
      differs ? "{}^2_1R\\,{}^1\\vec u_{C_2} \\neq {}^2\\vec u_{C_2}" : "{}^2_1R\\,{}^1\\vec u_{C_2} = {}^2\\vec u_{C_2}"));
  };
  t1.input.addEventListener("input", update);
  t2.input.addEventListener("input", update);
  update();
}

// ---------------------------------------------------------------------------------------------------------
// 4. Euler's equation (lesson 5): ω, L = ᶜIω and the gyroscopic moment ω × ᶜIω

function eulerWidget(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
  const mag = slider({ name: "omega", label: "|\\vec\\omega|", min: 0, max: 5, step: 0.1, value: Number(cfg.omega ?? 2), unit: "rad/s", fmt });
  const az = slider({ name: "azimuth", label: "\\alpha", min: 0, max: 360, step: 5, value: Number(cfg.azimuth ?? 30), unit: "°", fmt });
  const el = slider({ name: "elevation", label: "\\beta", min: -90, max: 90, step: 5, value: Number(cfg.elevation ?? 35), unit: "°", fmt });
  const presets = h("div", { class: "presets" });
  for (const [name, a, b] of [["x", 0, 0], ["y", 90, 0], ["z", 0, 90], ["x+y+z", 45, 35]]) {
    const btn = h("button", { type: "button", class: "btn ghost", text: `ω ∥ ${name}` });
    btn.addEventListener("click", () => { az.input.value = a; el.input.value = b; az.input.dispatchEvent(new Event("input")); el.input.dispatchEvent(new Event("input")); });
    presets.append(btn);
  }
  const svg = s("svg", { viewBox: "0 0 420 340", class: "iso", role: "img" });
  const out = h("div", { class: "matrices" });
  root.replaceChildren(h("div", { class: "widget-controls" }, mag.el, az.el, el.el, presets), h("div", { class: "widget-body" }, svg, out));
  const get = latest((b) => api("/api/lessons/widgets/cuboid", b));
  const dims = { m: Number(cfg.m ?? 12), w: Number(cfg.w ?? 1), l: Number(cfg.l ?? 2), h: Number(cfg.h ?? 0.5) };
  const update = async () => {
    const a = (az.value * Math.PI) / 180, b = (el.value * Math.PI) / 180;
    const omega = [Math.cos(b) * Math.cos(a), Math.cos(b) * Math.sin(a), Math.sin(b)].map((x) => x * mag.value);
    let d;
    try {
      d = await get({ ...dims, omega, omegad: [0, 0, 0] });
    } catch (exc) {
      out.replaceChildren(h("p", { class: "error-line", text: exc.message }));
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
      cellValue(tex(h("div", { class: "matrix-block", "data-vector": "omega" }), `\\vec\\omega = ${texVec(e.omega, lang, 2)}\\,\\mathrm{rad/s}`, true), e.omega),
      cellValue(tex(h("div", { class: "matrix-block", "data-vector": "L" }), `{}^C I\\,\\vec\\omega = ${texVec(e.I_omega, lang, 2)}\\,\\mathrm{kg\\,m^2/s}`, true), e.I_omega),
      cellValue(tex(h("div", { class: "matrix-block", "data-vector": "n_c" }), `\\vec n_C = \\vec\\omega\\times{}^C I\\,\\vec\\omega = ${texVec(e.n_c, lang, 2)}\\,\\mathrm{N\\,m}`, true), e.n_c),
      cellValue(tex(h("p", { class: "hint" }), `\\angle(\\vec\\omega, {}^C I\\vec\\omega) = ${texNum(deg, lang, 1)}^\\circ`), deg),
    );
  };
  for (const x of [mag, az, el]) x.input.addEventListener("input", update);
  update();
}

// ---------------------------------------------------------------------------------------------------------
// 5. the mass matrix (lesson 8): M(θ), eigenvalues > 0, e_kin = ½θ̇ᵀMθ̇ as an ellipse

function massMatrixWidget(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
  const t2 = slider({ name: "theta2", label: "\\theta_2", min: -180, max: 180, step: 5, value: Number(cfg.theta2 ?? 45), unit: "°", fmt });
  const d1 = slider({ name: "dtheta1", label: "\\dot\\theta_1", min: -3, max: 3, step: 0.1, value: Number(cfg.dtheta1 ?? 1), unit: "rad/s", fmt });
  const d2 = slider({ name: "dtheta2", label: "\\dot\\theta_2", min: -3, max: 3, step: 0.1, value: Number(cfg.dtheta2 ?? -0.5), unit: "rad/s", fmt });
  const svg = s("svg", { viewBox: "-3.3 -3.3 6.6 6.6", class: "plane", role: "img" });
  const out = h("div", { class: "matrices" });
  root.replaceChildren(h("div", { class: "widget-controls" }, t2.el, d1.el, d2.el), h("div", { class: "widget-body" }, svg, out));
  const get = latest((b) => api("/api/lessons/widgets/mass-matrix", b));
  const update = async () => {
    const qd = [d1.value, d2.value];
    let d;
    try {
      d = await get({ robot: "lecture-2link", q: [0, (t2.value * Math.PI) / 180], qd });
    } catch (exc) {
      out.replaceChildren(h("p", { class: "error-line", text: exc.message }));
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
    svg.append(s("polygon", { points: pts.join(" "), fill: "rgba(31,119,180,0.12)", stroke: COLORS.inertial, "stroke-width": R / 75 }));
    svg.append(s("circle", { cx: qd[0], cy: -qd[1], r: R / 34, fill: COLORS.friction }));
    const M = d.M;
    out.replaceChildren(
      cellValue(tex(h("div", { class: "matrix-block", "data-matrix": "M" }), `M(\\vec\\theta) = ${texMatrix(M, lang)}\\,\\mathrm{kg\\,m^2}`, true), M),
      cellValue(tex(h("div", { class: "matrix-block", "data-vector": "eig" }), `\\lambda_{1,2} = ${texNum(l1, lang)},\\; ${texNum(l2, lang)} > 0`, true), d.eigenvalues),
      cellValue(tex(h("div", { class: "matrix-block", "data-vector": "ekin" }), `e_{kin} = \\tfrac12\\,\\dot{\\vec\\theta}^T M\\,\\dot{\\vec\\theta} = ${texNum(d.e_kin, lang)}\\,\\mathrm{J}`, true), d.e_kin),
    );
  };
  for (const x of [t2, d1, d2]) x.input.addEventListener("input", update);
  update();
}

// ---------------------------------------------------------------------------------------------------------
// 6. operation counts (lesson 9)

function opcountsWidget(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
  const n = slider({ name: "n", label: "n", min: 1, max: 12, step: 1, value: Number(cfg.n ?? 6), fmt });
  const svg = s("svg", { viewBox: "0 0 520 320", class: "chart", role: "img" });
  const out = h("div", { class: "matrices" });
  root.replaceChildren(h("div", { class: "widget-controls" }, n.el), h("div", { class: "widget-body" }, svg, out));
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
    const t = h("table", { class: "widget-table" });
    for (const key of Object.keys(names)) {
      t.append(h("tr", {}, h("th", {}, h("i", { class: "swatch", style: `--part:${col[key]}` }), ` ${names[key]}`), cellValue(h("td", { class: "num", "data-count": key, text: String(r[key]) }), r[key])));
    }
    t.append(h("tr", {}, tex(h("th"), "N_{L}/N_{NE}\\ (\\times)"), cellValue(h("td", { class: "num", "data-count": "ratio_mul", text: fmt(r.ratio_mul, 1) }), r.ratio_mul)));
    out.replaceChildren(t);
  };
  api("/api/lessons/widgets/opcounts?n_max=12").then((d) => { rows = d; draw(); }).catch((exc) => out.replaceChildren(h("p", { class: "error-line", text: exc.message })));
  n.input.addEventListener("input", () => rows && draw());
}

const WIDGETS = {
  "rotating-frame": rotatingFrame,
  cuboid: cuboidWidget,
  geometry: geometryWidget,
  euler: eulerWidget,
  "mass-matrix": massMatrixWidget,
  opcounts: opcountsWidget,
};

export function initWidgets(root, ctx) {
  for (const el of root.querySelectorAll(".widget[data-widget]")) {
    const fn = WIDGETS[el.dataset.widget];
    if (!fn) continue;
    let cfg = {};
    try {
      cfg = JSON.parse(el.dataset.config || "{}");
    } catch {
      cfg = {};
    }
    try {
      fn(el, cfg, ctx);
      el.dataset.ready = "1";
    } catch (exc) {
      el.replaceChildren(h("p", { class: "error-line", text: String(exc.message || exc) }));
    }
  }
}
