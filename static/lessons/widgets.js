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
// 1. a point in a rotating frame (lesson 2): Coriolis 2ω×v, centripetal ω×(ω×q), moving origin

function rotatingFrame(root, cfg, { lang, ui }) {
  const fmt = makeFmt(lang);
  const L = lang === "de"
    ? { play: "Start", pause: "Pause", origin: "Ursprung von B bewegt sich (Kreisbahn)", cor: "Coriolis", cen: "Zentripetal", org: "Ursprung", tot: "Summe", trail: "Bahn in A" }
    : { play: "Play", pause: "Pause", origin: "origin of B moves (on a circle)", cor: "Coriolis", cen: "centripetal", org: "origin", tot: "total", trail: "path in A" };
  const w = slider({ name: "omega", label: "{}^A\\omega_B", min: -3, max: 3, step: 0.1, value: Number(cfg.omega ?? 1.5), unit: "rad/s", fmt });
  const v = slider({ name: "v", label: "|{}^B\\vec v_q|", min: 0, max: 1, step: 0.05, value: Number(cfg.v ?? 0.4), unit: "m/s", fmt });
  const moving = h("input", { type: "checkbox", "data-param": "moving" });
  moving.checked = cfg.moving === "1";
  const play = h("button", { type: "button", class: "btn", text: L.pause });
  const controls = h("div", { class: "widget-controls" }, w.el, v.el, h("label", { class: "check" }, moving, h("span", { text: L.origin })), play);
  const W = 560, H = 420, scale = 150, acc = 22;
  const canvas = h("canvas", { width: String(W * devicePixelRatio), height: String(H * devicePixelRatio), class: "anim", role: "img", "aria-label": "rotating frame" });
  canvas.style.width = `${W}px`;
  canvas.style.maxWidth = "100%";
  const read = h("table", { class: "widget-table" });
  const legend = h("div", { class: "legend" });
  for (const [k, c] of [["cor", COLORS.coriolis], ["cen", COLORS.inertial], ["org", COLORS.tool], ["tot", COLORS.total]]) {
    legend.append(h("span", {}, h("i", { class: "swatch", style: `--part:${c}` }), ` ${L[k]}`));
  }
  root.replaceChildren(controls, h("div", { class: "widget-body" }, canvas, h("div", { class: "widget-side" }, legend, read)));
  const g = canvas.getContext("2d");
  g.scale(devicePixelRatio, devicePixelRatio);
  let t = 0, r = 0.3, dir = 1, running = true, last = null;
  const trail = [];
  const R0 = 0.45, Om = 0.7;
  play.addEventListener("click", () => {
    running = !running;
    play.textContent = running ? L.pause : L.play;
    if (running) requestAnimationFrame(frame);
  });
  const toPx = (x, y) => [W / 2 + x * scale, H / 2 - y * scale];
  const draw = (terms, O, q) => {
    g.clearRect(0, 0, W, H);
    g.lineWidth = 1;
    g.strokeStyle = "#c5ccd5";
    g.beginPath();
    g.moveTo(0, H / 2); g.lineTo(W, H / 2); g.moveTo(W / 2, 0); g.lineTo(W / 2, H);
    g.stroke();
    g.fillStyle = "#4f5866";
    g.font = "13px system-ui, sans-serif";
    g.fillText("x_A", W - 30, H / 2 - 6);
    g.fillText("y_A", W / 2 + 6, 14);
    g.strokeStyle = "#9aa4b1";
    g.beginPath();
    trail.forEach(([x, y], k) => (k ? g.lineTo(...toPx(x, y)) : g.moveTo(...toPx(x, y))));
    g.stroke();
    const phi = terms.phi;
    const [ox, oy] = toPx(O[0], O[1]);
    const [ex, ey] = toPx(O[0] + 1.15 * Math.cos(phi), O[1] + 1.15 * Math.sin(phi));
    g.strokeStyle = "#0f5e63";
    g.lineWidth = 4;
    g.beginPath(); g.moveTo(ox, oy); g.lineTo(ex, ey); g.stroke();
    g.lineWidth = 1.5;
    const [yx, yy] = toPx(O[0] - 0.3 * Math.sin(phi), O[1] + 0.3 * Math.cos(phi));
    g.beginPath(); g.moveTo(ox, oy); g.lineTo(yx, yy); g.stroke();
    g.fillStyle = "#0f5e63";
    g.fillText("x_B", ex + 4, ey);
    g.fillText("y_B", yx + 4, yy);
    g.beginPath(); g.arc(ox, oy, 4, 0, 2 * Math.PI); g.fill();
    const [px, py] = toPx(q[0], q[1]);
    const arrowTo = (vec, color) => {
      const len = Math.hypot(vec[0], vec[1]) * acc;
      const k = len > 170 ? 170 / len : 1;
      const x2 = px + vec[0] * acc * k, y2 = py - vec[1] * acc * k;
      g.strokeStyle = color; g.fillStyle = color; g.lineWidth = 2.5;
      g.beginPath(); g.moveTo(px, py); g.lineTo(x2, y2); g.stroke();
      const a = Math.atan2(y2 - py, x2 - px);
      if (Math.hypot(x2 - px, y2 - py) > 6) {
        g.beginPath(); g.moveTo(x2, y2);
        g.lineTo(x2 - 9 * Math.cos(a - 0.4), y2 - 9 * Math.sin(a - 0.4));
        g.lineTo(x2 - 9 * Math.cos(a + 0.4), y2 - 9 * Math.sin(a + 0.4));
        g.fill();
      }
    };
    arrowTo(terms.coriolis, COLORS.coriolis);
    arrowTo(terms.centripetal, COLORS.inertial);
    if (moving.checked) arrowTo(terms.origin, COLORS.tool);
    arrowTo(terms.total, COLORS.total);
    g.fillStyle = "#d62728";
    g.beginPath(); g.arc(px, py, 7, 0, 2 * Math.PI); g.fill();
  };
  const table = (terms) => {
    const rows = [
      ["2\\,{}^A\\vec\\omega_B\\times{}^A_BR\\,{}^B\\vec v_q", terms.coriolis],
      ["{}^A\\vec\\omega_B\\times({}^A\\vec\\omega_B\\times{}^A_BR\\,{}^B\\vec q)", terms.centripetal],
      ["{}^A\\dot{\\vec v}_{O_B}", terms.origin],
      ["{}^A\\dot{\\vec v}_q", terms.total],
    ];
    read.replaceChildren(...rows.map(([lab, vec]) => h("tr", {}, tex(h("th"), lab),
      cellValue(h("td", { class: "num", text: `(${fmt(vec[0], 2)}; ${fmt(vec[1], 2)}) m/s²` }), vec))));
  };
  const state = () => {
    const om = w.value;
    const phi = om * t;
    const c = Math.cos(phi), sn = Math.sin(phi);
    const O = moving.checked ? [R0 * Math.cos(Om * t) - R0, R0 * Math.sin(Om * t)] : [0, 0];
    const a0 = moving.checked ? [-Om * Om * R0 * Math.cos(Om * t), -Om * Om * R0 * Math.sin(Om * t)] : [0, 0];
    const vb = dir * v.value;
    const Rq = [c * r, sn * r], Rv = [c * vb, sn * vb];
    const coriolis = [-2 * om * Rv[1], 2 * om * Rv[0]]; // 2 ω e_z × R·ᴮv
    const centripetal = [-om * om * Rq[0], -om * om * Rq[1]]; // ω × (ω × R·ᴮq)
    const total = [a0[0] + coriolis[0] + centripetal[0], a0[1] + coriolis[1] + centripetal[1]];
    return { phi, O, q: [O[0] + Rq[0], O[1] + Rq[1]], terms: { phi, coriolis, centripetal, origin: a0, total } };
  };
  let tick = 0;
  function frame(now) {
    if (!root.isConnected) return;
    const dt = last === null ? 0 : Math.min(0.05, (now - last) / 1000);
    last = now;
    if (running) {
      t += dt;
      r += dir * v.value * dt;
      if (r > 1.0) { r = 1.0; dir = -1; }
      if (r < 0.15) { r = 0.15; dir = 1; }
    }
    const st = state();
    trail.push(st.q);
    if (trail.length > 420) trail.shift();
    draw(st.terms, st.O, st.q);
    if (tick++ % 6 === 0) table(st.terms);
    if (running) requestAnimationFrame(frame);
    else last = null;
  }
  for (const inp of [w.input, v.input, moving]) inp.addEventListener("input", () => { trail.length = 0; if (!running) frame(performance.now()); });
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------------------------------------------------
// 2. the lecture's cuboid (lesson 3): ᴬI, ᶜI, Steiner, principal axes

function iso([x, y, z], k, cx, cy) {
  return [cx + (x - y) * 0.866 * k, cy + (x + y) * 0.5 * k - z * k];
}

function cuboidWidget(root, cfg, { lang }) {
  const fmt = makeFmt(lang);
  const sl = [
    slider({ name: "w", label: "w", min: 0.1, max: 3, step: 0.1, value: Number(cfg.w ?? 1), unit: "m", fmt }),
    slider({ name: "l", label: "l", min: 0.1, max: 3, step: 0.1, value: Number(cfg.l ?? 2), unit: "m", fmt }),
    slider({ name: "h", label: "h", min: 0.1, max: 3, step: 0.1, value: Number(cfg.h ?? 3), unit: "m", fmt }),
    slider({ name: "m", label: "m", min: 1, max: 20, step: 1, value: Number(cfg.m ?? 12), unit: "kg", fmt }),
  ];
  const svg = s("svg", { viewBox: "0 0 420 360", class: "iso", role: "img" });
  const mats = h("div", { class: "matrices" });
  root.replaceChildren(h("div", { class: "widget-controls" }, ...sl.map((x) => x.el)),
    h("div", { class: "widget-body" }, svg, mats));
  const get = latest((b) => api("/api/lessons/widgets/cuboid", b));
  const matBlock = (key, label, M, note = "") => {
    const box = h("div", { class: "matrix-block", "data-matrix": key });
    cellValue(box, M);
    box.append(tex(h("div"), `${label} = ${texMatrix(M, lang, 2)}\\,\\mathrm{kg\\,m^2}`, true));
    if (note) box.append(h("p", { class: "hint", text: note }));
    return box;
  };
  const update = async () => {
    const [w, l, hh, m] = sl.map((x) => x.value);
    let d;
    try {
      d = await get({ m, w, l, h: hh });
    } catch (exc) {
      mats.replaceChildren(h("p", { class: "error-line", text: exc.message }));
      return;
    }
    if (!d) return;
    // drawing
    const k = 150 / Math.max(w, l, hh, 1);
    const cx = 210, cy = 200;
    const P = (p) => iso(p, k * 0.75, cx, cy);
    svg.replaceChildren();
    const corners = [[0, 0, 0], [w, 0, 0], [w, l, 0], [0, l, 0], [0, 0, hh], [w, 0, hh], [w, l, hh], [0, l, hh]];
    const faces = [[4, 5, 6, 7], [1, 2, 6, 5], [3, 2, 6, 7]];
    for (const f of faces) {
      svg.append(s("polygon", { points: f.map((i) => P(corners[i]).join(",")).join(" "), fill: "rgba(15,94,99,0.10)", stroke: "#0f5e63", "stroke-width": 1.2 }));
    }
    for (const [a, b] of [[0, 1], [0, 3], [0, 4]]) {
      const [x1, y1] = P(corners[a]), [x2, y2] = P(corners[b]);
      svg.append(s("line", { x1, y1, x2, y2, stroke: "#0f5e63", "stroke-dasharray": "4 3" }));
    }
    const [ax, ay] = P([0, 0, 0]);
    const axes = [["x_A", [1, 0, 0], "#d62728"], ["y_A", [0, 1, 0], "#2ca02c"], ["z_A", [0, 0, 1], "#1f77b4"]];
    for (const [name, dir, c] of axes) {
      const [x2, y2] = P(dir.map((t) => t * Math.max(w, l, hh) * 1.25));
      svg.append(arrow(ax, ay, x2, y2, c, 1.6, name));
    }
    const R = d.principal_corner.axes;
    for (let j = 0; j < 3; j++) {
      const dir = [R[0][j], R[1][j], R[2][j]].map((t) => t * Math.max(w, l, hh) * 0.9);
      const [x2, y2] = P(dir);
      svg.append(s("line", { x1: ax, y1: ay, x2, y2, stroke: "#ff7f0e", "stroke-width": 2.5 }));
      svg.append(s("text", { x: x2 + 4, y: y2, fill: "#ff7f0e", "font-size": 12, "font-weight": 700, text: `${j + 1}` }));
    }
    const [ccx, ccy] = P(d.u_c);
    svg.append(s("circle", { cx: ccx, cy: ccy, r: 4.5, fill: "#222" }));
    svg.append(s("text", { x: ccx + 6, y: ccy - 4, "font-size": 13, text: "C" }));
    svg.append(s("text", { x: ax - 16, y: ay + 16, "font-size": 13, text: "A" }));
    // matrices
    const pm = d.principal_corner.moments;
    mats.replaceChildren(
      matBlock("I_corner", "{}^A I", d.I_corner),
      matBlock("I_center", "{}^C I", d.I_center),
      matBlock("steiner_term", "m\\,({}^A\\vec u_C^T\\,{}^A\\vec u_C\\,E_3 - {}^A\\vec u_C\\,{}^A\\vec u_C^T)", d.steiner_term),
      cellValue(tex(h("div", { class: "matrix-block", "data-matrix": "principal" }),
        `I_1, I_2, I_3 = ${pm.map((x) => texNum(x, lang)).join(",\\; ")}\\;\\mathrm{kg\\,m^2}`, true), pm),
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
