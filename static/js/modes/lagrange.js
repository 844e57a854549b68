// Lab mode "Lagrange": the symbolic equations of motion of a small DH robot (≤ 3 joints), derived
// on the server with sympy (POST /api/robots/{id}/lagrange), rendered with the vendored KaTeX, and
// evaluated next to the Newton–Euler numbers of POST /api/robots/{id}/dynamics.
//
// The lecture ("Methode nach Lagrange"): τ_i = d/dt ∂l/∂θ̇_i − ∂l/∂θ_i, l = e_kin − e_pot,
// e_kin,i = ½ m_i v_Ciᵀ v_Ci + ½ ⁱω_iᵀ ᶜI_i ⁱω_i, e_pot,i = −m_i ⁰gᵀ ⁰u_Ci, τ = M(θ)θ̈ + n(θ, θ̇) + g(θ).
// Friction Rθ̇ is not part of the Lagrangian, so Lagrange's τ is compared with /dynamics' τ − Rθ̇.
//
// Test hooks: [data-lg-math="<key>"] (the rendered expressions), [data-lg="tau|n|g"][data-joint]
// and [data-lg="M"][data-joint][data-col] (Lagrange's numbers, data-value), [data-ne="…"] (the
// /dynamics numbers), [data-diff="…"], [data-lg-state] (the state evaluated, JSON),
// [data-lg-refusal] (the box shown when the server refuses; data-lecture-mul="ne,la" once the lecture's
// counts for this n have arrived from GET /api/opcounts).
//
// The torque parts' TeX, colours and units come from static/notation.json (js/notation.js); the
// lecture's operation counts from GET /api/opcounts (field `lecture`).

import { t, getLang, apply as applyI18n } from "../i18n.js";
import { registerStrings } from "./shared/strings.js";
import { api as http, ApiError } from "../api.js";
import { tex } from "../math.js";
import { loadNotation } from "../notation.js";
import { el, tr, ensureModesCss, copyText } from "./shared/dom.js";
import { fmt, sig, sci, int, listSep } from "../format.js";

const stringsReady = registerStrings({
  en: {
    "lg.title": "Lagrange: the equations of motion in closed form",
    "lg.intro": "From the energies alone: the Lagrange function l = e_kin − e_pot is differentiated symbolically (sympy, on the server) for this robot.",
    "lg.loading": "Deriving the equations symbolically …",
    "lg.derived": "Derived symbolically in {s} s (sympy, kept for this robot). Shorthand: c_i = cos θ_i, s_i = sin θ_i, c_12 = cos(θ_1 + θ_2); SI units; the numbers are this robot's parameters.",
    "lg.evaluate": "Evaluate at the current state",
    "lg.compare": "Newton–Euler vs Lagrange: the effort →",
    "lg.copy": "Copy LaTeX",
    "lg.copied": "LaTeX copied",
    "lg.copy_failed": "Could not copy: select the formula's text instead",
    "lg.sec.equation": "Equation of motion after Lagrange",
    "lg.sec.ekin": "Kinetic energy",
    "lg.sec.epot": "Potential energy",
    "lg.sec.M": "Mass matrix M(θ)",
    "lg.sec.n": "Centrifugal and Coriolis terms n(θ, θ̇)",
    "lg.sec.g": "Gravity terms g(θ)",
    "lg.sec.tau": "Joint torques τ: the inverse problem",
    "lg.link": "Link {i}",
    "lg.part.lin": "linear part",
    "lg.part.rot": "rotational part",
    "lg.part.sum": "link {i}",
    "lg.part.total": "total",
    "lg.part.kin": "centre of mass and angular velocity",
    "lg.part.epot": "link {i}",
    "lg.ekin_quadratic": "the same as a quadratic form",
    "lg.eval.title": "At the current state: Lagrange next to Newton–Euler",
    "lg.eval.follow": "Follows the sliders.",
    "lg.eval.joint": "joint",
    "lg.eval.lagrange": "Lagrange",
    "lg.eval.ne": "Newton–Euler",
    "lg.eval.friction": "friction",
    "lg.eval.ne_minus_r": "N–E − friction",
    "lg.eval.diff": "difference",
    "lg.eval.max": "largest difference |Δ|: {v}",
    "lg.eval.agree": "Both methods give the same numbers, up to rounding.",
    "lg.eval.disagree": "The methods disagree by more than rounding: {v}.",
    "lg.eval.M": "M(θ) after Lagrange",
    "lg.eval.gravity_note": "Lagrange uses the robot's own gravity; the page's gravity switch and tool load are not part of this comparison.",
    "lg.friction_note": "Friction R·θ̇ is not part of the Lagrange function l = e_kin − e_pot: Lagrange's τ here is M(θ)θ̈ + n(θ, θ̇) + g(θ), to be compared with the τ of /dynamics minus R·θ̇.",
    "lg.q_note": "The slide writes “Für die Bewegungsgleichung mit Drehmoment-Vektor Q gilt …”: the Q is a stray symbol; the vector on both sides is τ.",
    "lg.refused.title": "No symbolic Lagrange for this robot",
    "lg.refused.server": "The server says: {detail}",
    "lg.refused.why": "Symbolic Lagrange stops at three joints here (and needs a DH table). The expressions of M(θ), n(θ, θ̇) and g(θ) grow like O(n⁴) with the number of joints, here n = {n}.",
    "lg.refused.counts": "The lecture counts {la} multiplications for Lagrange against {ne} for Newton–Euler at n = {n}, about {ratio}× as many.",
    "lg.refused.closed": "The closed form of such an arm fills pages; Newton–Euler computes the same τ numerically, link by link, in microseconds.",
    "lg.refused.urdf": "This robot is defined by a URDF file: there is no DH table to derive from.",
    "lg.refused.use": "Use the Newton–Euler tab for this robot; the comparison page shows the effort of both methods.",
    "lg.error": "Lagrange: {detail}",
  },
  de: {
    "lg.title": "Lagrange: die Bewegungsgleichungen in geschlossener Form",
    "lg.intro": "Allein aus den Energien: Die Lagrange-Funktion l = e_kin − e_pot wird für diesen Roboter symbolisch abgeleitet (sympy, auf dem Server).",
    "lg.loading": "Die Gleichungen werden symbolisch hergeleitet …",
    "lg.derived": "Symbolisch hergeleitet in {s} s (sympy, für diesen Roboter gespeichert). Abkürzungen: c_i = cos θ_i, s_i = sin θ_i, c_12 = cos(θ_1 + θ_2); SI-Einheiten; die Zahlen sind die Parameter dieses Roboters.",
    "lg.evaluate": "Im aktuellen Zustand auswerten",
    "lg.compare": "Newton–Euler und Lagrange im Vergleich: der Aufwand →",
    "lg.copy": "LaTeX kopieren",
    "lg.copied": "LaTeX kopiert",
    "lg.copy_failed": "Kopieren nicht möglich: bitte den Text der Formel markieren",
    "lg.sec.equation": "Bewegungsgleichung nach Lagrange",
    "lg.sec.ekin": "Kinetische Energie",
    "lg.sec.epot": "Potentielle Energie",
    "lg.sec.M": "Massenträgheitsmatrix M(θ)",
    "lg.sec.n": "Zentrifugal- und Corioliskomponenten n(θ, θ̇)",
    "lg.sec.g": "Gravitationskomponenten g(θ)",
    "lg.sec.tau": "Stellmomente τ: das inverse dynamische Problem",
    "lg.link": "Armteil {i}",
    "lg.part.lin": "Linearer Anteil",
    "lg.part.rot": "Rotatorischer Anteil",
    "lg.part.sum": "Armteil {i}",
    "lg.part.total": "gesamt",
    "lg.part.kin": "Massenzentrum und Winkelgeschwindigkeit",
    "lg.part.epot": "Armteil {i}",
    "lg.ekin_quadratic": "dasselbe als quadratische Form",
    "lg.eval.title": "Im aktuellen Zustand: Lagrange neben Newton–Euler",
    "lg.eval.follow": "Folgt den Schiebereglern.",
    "lg.eval.joint": "Gelenk",
    "lg.eval.lagrange": "Lagrange",
    "lg.eval.ne": "Newton–Euler",
    "lg.eval.friction": "Reibung",
    "lg.eval.ne_minus_r": "N–E − Reibung",
    "lg.eval.diff": "Differenz",
    "lg.eval.max": "größte Abweichung |Δ|: {v}",
    "lg.eval.agree": "Beide Verfahren liefern dieselben Zahlen, bis auf Rundung.",
    "lg.eval.disagree": "Die Verfahren weichen um mehr als Rundung voneinander ab: {v}.",
    "lg.eval.M": "M(θ) nach Lagrange",
    "lg.eval.gravity_note": "Lagrange rechnet mit der Gravitation des Roboters; Gravitationsschalter und Werkzeuglast der Seite gehen in diesen Vergleich nicht ein.",
    "lg.friction_note": "Die Reibung R·θ̇ ist nicht Teil der Lagrange-Funktion l = e_kin − e_pot: Das τ nach Lagrange ist hier M(θ)θ̈ + n(θ, θ̇) + g(θ) und wird mit dem τ von /dynamics abzüglich R·θ̇ verglichen.",
    "lg.q_note": "Auf der Folie steht „Für die Bewegungsgleichung mit Drehmoment-Vektor Q gilt …“: Das Q ist ein verirrtes Symbol; gemeint ist auf beiden Seiten der Vektor τ.",
    "lg.refused.title": "Kein symbolischer Lagrange für diesen Roboter",
    "lg.refused.server": "Der Server meldet: {detail}",
    "lg.refused.why": "Der symbolische Lagrange endet hier bei drei Gelenken (und braucht eine DH-Tabelle). Die Ausdrücke von M(θ), n(θ, θ̇) und g(θ) wachsen mit O(n⁴) mit der Zahl der Gelenke, hier n = {n}.",
    "lg.refused.counts": "Die Vorlesung zählt für n = {n} Gelenke {la} Multiplikationen für Lagrange gegenüber {ne} für Newton–Euler, etwa {ratio}-mal so viele.",
    "lg.refused.closed": "Die geschlossene Form eines solchen Arms füllt Seiten; Newton–Euler rechnet dasselbe τ numerisch, Armteil für Armteil, in Mikrosekunden.",
    "lg.refused.urdf": "Dieser Roboter ist durch eine URDF-Datei beschrieben: Es gibt keine DH-Tabelle, aus der sich herleiten ließe.",
    "lg.refused.use": "Für diesen Roboter den Reiter Newton–Euler verwenden; die Vergleichsseite zeigt den Aufwand beider Verfahren.",
    "lg.error": "Lagrange: {detail}",
  },
});

const TH = "\\theta";
const DTH = "\\dot{\\theta}";
const VEC = (s) => `\\vec{${s}}`;
/** A part's TeX of the notation table (in θ) with θ as the vector of all joints, as on the slides. */
const vecTex = (src) => src.replace(/\\theta/g, VEC(TH));
/** The largest n of GET /api/opcounts. */
const OPCOUNTS_N_MAX = 12;

let mode = null;

/**
 * sympy's LaTeX for the screen: fractions inside matrices at full size and some space between the
 * rows (sympy's matrix cells are in text style, so ½ and c₂/2 came out tiny, and full-size rows
 * touched each other). The copied LaTeX is sympy's own.
 */
/**
 * An expression too wide for its card, as lines that fit: a column vector or a matrix one entry per
 * line ((lhs)_i = …, M_ij = …), anything else as one line; each line is set inline, so KaTeX may break
 * it after a top-level + or =.
 */
function splitLines(lhs, rhs) {
  const m = rhs.match(/^\\left\[\\begin\{matrix\}([\s\S]*)\\end\{matrix\}\\right\]$/);
  if (!m) return [`${lhs} = ${rhs}`];
  const head = lhs.split(" = ")[0];
  const rows = m[1].split("\\\\").map((r) => r.split("&"));
  const square = rows.length > 1 && rows.every((r) => r.length === rows.length);
  const sym = square ? head.replace(/\(.*$/, "") : `\\left(${head}\\right)`; // M(θ) → M_ij; (n(θ, θ̇))_i
  return rows.flatMap((r, i) => r.map((entry, j) => `${sym}_{${square ? `${i + 1}${j + 1}` : i + 1}} = ${entry.trim()}`));
}

/** The server's refusals (app/dynamics/lagrange.py check_supported) in German; anything else as sent. */
const REFUSAL_DE = [
  [/^robot '(.*)' is a (\w+) robot; the symbolic Lagrange derivation needs a standard-DH table/,
    (m) => `Roboter „${m[1]}“ ist ein ${m[2]}-Roboter; die symbolische Herleitung nach Lagrange braucht eine Standard-DH-Tabelle (hier Newton–Euler oder die Zerlegung mit pinocchio verwenden)`],
  [/^robot '(.*)' has (\d+) joints; the symbolic Lagrange derivation is limited to (\d+) joints/,
    (m) => `Roboter „${m[1]}“ hat ${m[2]} Gelenke; die symbolische Herleitung nach Lagrange ist auf ${m[3]} Gelenke beschränkt (ihre Ausdrücke wachsen wie O(n⁴)); hier Newton–Euler verwenden`],
  [/^joint (\d+) of '(.*)' does not move along (\S+) \(not DH\)$/,
    (m) => `Gelenk ${m[1]} von „${m[2]}“ bewegt sich nicht entlang ${m[3]} (kein DH)`],
];

function refusalText(detail) {
  if (getLang() !== "de" || typeof detail !== "string") return detail;
  for (const [re, fn] of REFUSAL_DE) {
    const m = detail.match(re);
    if (m) return fn(m);
  }
  return detail;
}

function forDisplay(src) {
  if (!src.includes("\\begin{matrix}")) return src;
  let out = src.replace(/\\frac\{/g, "\\dfrac{").replace(/\\\\(?!\[)/g, "\\\\[0.8em]");
  // a column vector (no "&"): left-aligned rows read better than centred ones of very different length
  if (!out.includes("&")) out = out.replace(/\\begin\{matrix\}/g, "\\begin{array}{l}").replace(/\\end\{matrix\}/g, "\\end{array}");
  return out;
}

export async function activate(api, panel) {
  ensureModesCss();
  const [notation] = await Promise.all([loadNotation(), stringsReady]);
  deactivate();
  mode = new LagrangeMode(api, panel, notation);
  await mode.start();
}

export function deactivate() {
  if (!mode) return;
  mode.destroy();
  mode = null;
}

class LagrangeMode {
  constructor(api, panel, notation) {
    this.api = api;
    this.N = notation;
    this.panel = panel;
    this.robot = api.robot;
    this.n = this.robot.dof;
    this.unsub = [];
    this.evalSeq = 0;
    this.evaluating = false; // after the first evaluation the numbers follow the sliders
    this.alive = true;
  }

  get robotId() {
    return this.robot.id;
  }

  async start() {
    this.build();
    this.onLang = () => this.relabel();
    window.addEventListener("robodyn:lang", this.onLang);
    this.unsub.push(this.api.onStateChange(() => {
      if (this.evaluating) {
        clearTimeout(this.timer);
        this.timer = setTimeout(() => this.evaluate(), 150);
      }
    }));
    await this.load();
  }

  destroy() {
    this.alive = false;
    clearTimeout(this.timer);
    for (const u of this.unsub) u();
    window.removeEventListener("robodyn:lang", this.onLang);
  }

  stateBody() {
    const s = this.api.state;
    return { q: s.q.slice(), qd: s.qd.slice(), qdd: s.qdd.slice() };
  }

  // ---- the panel ------------------------------------------------------------------------------
  build() {
    const P = this.panel;
    P.replaceChildren();
    P.classList.add("mode-lagrange-panel");
    this.evalBtn = el("button", { type: "button", class: "btn primary", dataset: { lgAction: "evaluate" }, disabled: true, onclick: () => { this.evaluating = true; this.evaluate(); } },
      tr("span", "lg.evaluate", t));
    this.compareLink = el("a", { class: "btn ghost", dataset: { lgAction: "compare" }, href: this.compareHref(), target: "_blank", rel: "noopener" }, tr("span", "lg.compare", t));
    const head = el("div", { class: "mode-head" },
      tr("h2", "lg.title", t),
      tr("p", "lg.intro", t, { class: "hint" }),
      el("div", { class: "lg-actions" }, this.evalBtn, this.compareLink));
    this.statusEl = el("p", { class: "hint lg-status", dataset: { lgStatus: "loading" }, text: t("lg.loading") });
    this.errorEl = el("div", { class: "error-line", role: "alert", hidden: true, dataset: { lgError: "" } });
    this.refusalEl = el("div", { class: "notice lg-refusal", hidden: true, dataset: { lgRefusal: "" } });
    this.evalEl = el("section", { class: "card lg-eval", hidden: true, dataset: { lgEval: "" } });
    this.mathEl = el("div", { class: "lg-sections" });
    this.notesEl = el("div", { class: "lg-notes" });
    P.append(head, this.statusEl, this.errorEl, this.refusalEl, this.evalEl, this.mathEl, this.notesEl);
  }

  compareHref() {
    const from = this.api.link();
    return `/compare?lang=${getLang()}&from=${encodeURIComponent(from)}`;
  }

  async load() {
    let res;
    try {
      res = await http(`/api/robots/${encodeURIComponent(this.robotId)}/lagrange`, { method: "POST", body: this.stateBody() });
    } catch (exc) {
      if (!this.alive) return;
      this.statusEl.hidden = true;
      if (exc instanceof ApiError && exc.status >= 400 && exc.status < 500) this.showRefusal(exc.detail || exc.message);
      else this.showError(exc.message || String(exc));
      return;
    }
    if (!this.alive) return;
    this.data = res;
    this.colourSections();
    this.statusEl.dataset.lgStatus = "ready";
    this.renderStatus();
    this.renderMath();
    this.renderNotes();
    this.evalBtn.disabled = false;
  }

  renderStatus() {
    if (this.data) this.statusEl.textContent = t("lg.derived", { s: fmt(this.data.derivation_seconds, 2) });
  }

  showError(detail) {
    this.errorDetail = detail;
    this.errorEl.hidden = !detail;
    this.errorEl.textContent = detail ? t("lg.error", { detail }) : "";
  }

  showRefusal(detail) {
    this.refusal = detail;
    this.renderRefusal();
    this.evalBtn.hidden = true; // nothing to evaluate
    this.loadLectureCounts();
  }

  /** The lecture's counts for this robot's n, from GET /api/opcounts (the server's one copy). */
  async loadLectureCounts() {
    if (this.lecture || this.n > OPCOUNTS_N_MAX) return;
    try {
      const rows = await http(`/api/opcounts?n_max=${this.n}`);
      this.lecture = rows.find((r) => r.n === this.n)?.lecture || null;
    } catch (exc) {
      console.warn("opcounts", exc); // the refusal stands without the numbers
      return;
    }
    if (this.alive && this.lecture) this.renderRefusal();
  }

  renderRefusal() {
    const n = this.n;
    const L = this.lecture;
    const counts = L
      ? t("lg.refused.counts", { n, la: int(L.lagrange.mul), ne: int(L.newton_euler.mul), ratio: Math.round(L.lagrange.mul / L.newton_euler.mul) })
      : "";
    const box = this.refusalEl;
    if (L) box.dataset.lectureMul = `${L.newton_euler.mul},${L.lagrange.mul}`;
    box.replaceChildren(
      el("div", { class: "lg-refusal-body" },
        el("h3", { text: t("lg.refused.title") }),
        el("p", { class: "lg-server", dataset: { lgServer: "" }, text: t("lg.refused.server", { detail: refusalText(this.refusal) }) }),
        this.robot.source === "urdf" ? el("p", { text: t("lg.refused.urdf") }) : null,
        el("p", { class: "lg-why", text: `${t("lg.refused.why", { n })} ${counts} ${t("lg.refused.closed")}` }),
        el("p", {}, t("lg.refused.use"), " ", el("a", { href: this.compareHref(), target: "_blank", rel: "noopener", text: t("lg.compare") }))),
    );
    box.hidden = false;
  }

  /** The sections of M, n and g in their part's colour (static/notation.json). */
  colourSections() {
    this.sectionColour = { M: this.N.COLOURS.inertial, n: this.N.COLOURS.coriolis, g: this.N.COLOURS.gravity };
  }

  // ---- the expressions --------------------------------------------------------------------------
  row(label, lhs, key, { small = false } = {}) {
    const L = this.data.latex;
    const rhs = L[key];
    const source = `${lhs} = ${rhs}`;
    (this.sources ||= new Map()).set(key, { lhs, rhs });
    const math = el("div", { class: `lg-math${small ? " small" : ""}`, dataset: { lgMath: key } });
    tex(math, forDisplay(source), { display: true });
    return el("div", { class: "lg-row" }, el("div", { class: "lg-label" }, label || ""), math, this.copyButton(key, source));
  }

  /** "Copy LaTeX": the expression's own LaTeX (not the display variant) to the clipboard. */
  copyButton(key, source) {
    return el("button", {
      type: "button", class: "btn small-btn lg-copy", dataset: { lgCopy: key, i18n: "lg.copy", latex: source }, text: t("lg.copy"),
      onclick: async () => this.api.toast(t((await copyText(source)) ? "lg.copied" : "lg.copy_failed")),
    });
  }

  fixedRow(label, source, key) {
    const math = el("div", { class: "lg-math", dataset: { lgMath: key } });
    tex(math, source, { display: true });
    return el("div", { class: "lg-row" }, el("div", { class: "lg-label" }, label || ""), math, this.copyButton(key, source));
  }

  section(key, ...rows) {
    const colour = this.sectionColour?.[key];
    return el("section", { class: `card lg-sec${colour ? " part" : ""}`, dataset: { lgSection: key }, style: colour ? `--part:${colour}` : null },
      tr("h3", `lg.sec.${key}`, t), ...rows);
  }

  labelText(key, params) {
    const span = el("span", { text: t(key, params) });
    span.dataset.i18nKey = key;
    span.dataset.i18nParams = JSON.stringify(params || {});
    return span;
  }

  renderMath() {
    const n = this.n;
    const links = [...Array(n).keys()].map((k) => k + 1);
    const eq = this.section(
      "equation",
      this.fixedRow(null, `\\tau_i = \\frac{d}{dt}\\frac{\\partial l}{\\partial ${DTH}_i} - \\frac{\\partial l}{\\partial ${TH}_i}\\quad(^{1}),\\qquad l(${VEC(TH)}, \\dot{${VEC(TH)}}) = e_{kin}(${VEC(TH)}, \\dot{${VEC(TH)}}) - e_{pot}(${VEC(TH)})`, "lagrange_equation"),
      this.fixedRow(null, `${VEC("\\tau")} = \\frac{d}{dt}\\frac{\\partial e_{kin}}{\\partial \\dot{${VEC(TH)}}} - \\frac{\\partial e_{kin}}{\\partial ${VEC(TH)}} + \\frac{\\partial e_{pot}}{\\partial ${VEC(TH)}} = ${["inertial", "coriolis", "gravity"].map((p) => vecTex(this.N.partTex(p))).join(" + ")}`, "manipulator_equation"),
    );
    const ekinRows = [
      this.fixedRow(null, `e_{kin,i} = \\underbrace{\\tfrac{1}{2}\\, m_i\\, ${VEC("v")}_{C_i}^{T}\\, ${VEC("v")}_{C_i}}_{\\text{${this.plain("lg.part.lin")}}} + \\underbrace{\\tfrac{1}{2}\\, {}^{i}${VEC("\\omega")}_i^{T}\\; {}^{C}I_i\\; {}^{i}${VEC("\\omega")}_i}_{\\text{${this.plain("lg.part.rot")}}}`, "e_kin_general"),
    ];
    for (const i of links) {
      ekinRows.push(
        el("h4", { class: "lg-link" }, this.labelText("lg.link", { i })),
        this.row(this.labelText("lg.part.kin"), `{}^{0}${VEC("u")}_{C_{${i}}}`, `u_c_${i}`, { small: true }),
        this.row(null, `{}^{${i}}${VEC("\\omega")}_{${i}}`, `omega_${i}`, { small: true }),
        this.row(this.labelText("lg.part.lin"), `e_{kin,lin,${i}}`, `e_kin_lin_${i}`),
        this.row(this.labelText("lg.part.rot"), `e_{kin,rot,${i}}`, `e_kin_rot_${i}`),
        this.row(this.labelText("lg.part.sum", { i }), `e_{kin,${i}}`, `e_kin_${i}`),
      );
    }
    ekinRows.push(
      el("h4", { class: "lg-link" }, this.labelText("lg.part.total")),
      this.row(null, `e_{kin} = \\sum_{i=1}^{${n}} e_{kin,i}`, "e_kin"),
      this.fixedRow(this.labelText("lg.ekin_quadratic"), `e_{kin}(${VEC(TH)}, \\dot{${VEC(TH)}}) = \\tfrac{1}{2}\\,\\dot{${VEC(TH)}}^{T} M(${VEC(TH)})\\,\\dot{${VEC(TH)}}`, "e_kin_quadratic"),
    );
    const epotRows = [
      this.fixedRow(null, `e_{pot,i} = -m_i\\, {}^{0}${VEC("g")}^{T}\\, {}^{0}${VEC("u")}_{C_i}\\qquad(e_{pot,ref_i} = 0)`, "e_pot_general"),
      ...links.map((i) => this.row(this.labelText("lg.part.epot", { i }), `e_{pot,${i}}`, `e_pot_${i}`)),
      this.row(this.labelText("lg.part.total"), `e_{pot} = \\sum_{i=1}^{${n}} e_{pot,i}`, "e_pot"),
    ];
    this.mathEl.replaceChildren(
      eq,
      this.section("ekin", ...ekinRows),
      this.section("epot", ...epotRows),
      this.section("M", this.row(null, `M(${VEC(TH)})`, "M")),
      this.section("n", this.row(null, vecTex(this.N.partTex("coriolis")), "n")),
      this.section("g", this.row(null, vecTex(this.N.partTex("gravity")), "g")),
      this.section("tau", this.row(null, `${VEC("\\tau")} = M\\ddot{${VEC(TH)}} + n + g`, "tau")),
    );
    this.fitMath();
  }

  /** Expressions wider than their card are split into lines that fit (no clipped expression). */
  fitMath() {
    for (const math of this.mathEl.querySelectorAll(".lg-math[data-lg-math]")) {
      const src = this.sources?.get(math.dataset.lgMath);
      if (!src || !math.clientWidth || math.scrollWidth <= math.clientWidth + 1) continue;
      math.replaceChildren();
      math.classList.add("wrap");
      for (const line of splitLines(src.lhs, src.rhs)) {
        const div = el("div", { class: "lg-line" });
        math.append(div);
        tex(div, `\\displaystyle ${line}`, { display: false });
      }
    }
  }

  /** A translated string safe inside \text{…}. */
  plain(key) {
    return t(key).replace(/[\\{}$&#^_%~]/g, "");
  }

  renderNotes() {
    this.notesEl.replaceChildren(
      el("p", { class: "hint lg-note", dataset: { lgNote: "friction" }, text: t("lg.friction_note") }),
      el("p", { class: "hint lg-note lg-footnote", dataset: { lgNote: "q" } }, el("sup", { text: "1" }), " ", t("lg.q_note")),
    );
  }

  relabel() {
    applyI18n(this.panel);
    for (const span of this.panel.querySelectorAll("[data-i18n-key]")) {
      span.textContent = t(span.dataset.i18nKey, JSON.parse(span.dataset.i18nParams || "{}"));
    }
    this.compareLink.href = this.compareHref();
    this.renderStatus();
    if (this.data) {
      // the \text{} labels inside the general e_kin formula are translated: render it again
      this.renderMath();
      this.renderNotes();
    }
    if (this.refusal) this.showRefusal(this.refusal);
    if (this.errorDetail) this.showError(this.errorDetail);
    if (this.lastEval) this.renderEval(...this.lastEval);
  }

  // ---- evaluation next to Newton–Euler -------------------------------------------------------
  async evaluate() {
    const body = this.stateBody();
    const seq = ++this.evalSeq;
    const path = (what) => `/api/robots/${encodeURIComponent(this.robotId)}/${what}`;
    let lg;
    let ne;
    try {
      [lg, ne] = await Promise.all([
        http(path("lagrange"), { method: "POST", body }),
        http(path("dynamics"), { method: "POST", body }),
      ]);
    } catch (exc) {
      if (!this.alive || seq !== this.evalSeq) return;
      this.showError(exc.message || String(exc));
      return;
    }
    if (!this.alive || seq !== this.evalSeq) return; // a newer evaluation was started
    this.showError(null);
    this.lastEval = [body, lg, ne];
    this.renderEval(body, lg, ne);
  }

  renderEval(body, lg, ne) {
    const n = this.n;
    const unit = (i) => this.N.unit("tau", this.robot.joints[i].type === "prismatic");
    const cell = (attr, key, i, v, extra = {}) => el("td", { class: "num", dataset: { [attr]: key, joint: String(i), value: String(v), ...extra }, text: sig(v, 6) });
    const diffCell = (key, i, v) => el("td", { class: "num diff", dataset: { diff: key, joint: String(i), value: String(v) }, text: sci(v, 1) });
    const head = (...keys) => el("thead", {}, el("tr", {}, ...keys.map((k) => (k.startsWith("lg.") ? tr("th", k, t) : el("th", { html: k })))));
    let maxDiff = 0;
    const neMinusR = ne.tau.map((v, i) => v - ne.friction[i]);
    const tauRows = [...Array(n).keys()].map((i) => {
      const d = lg.tau[i] - neMinusR[i];
      maxDiff = Math.max(maxDiff, Math.abs(d));
      return el("tr", {},
        el("th", { scope: "row", text: `${i + 1}` }),
        cell("lg", "tau", i, lg.tau[i]),
        cell("ne", "tau", i, ne.tau[i]),
        cell("ne", "friction", i, ne.friction[i]),
        cell("ne", "tau_minus_friction", i, neMinusR[i]),
        diffCell("tau", i, d),
        el("td", { class: "unit", text: unit(i) }));
    });
    const tauTable = el("table", { class: "lg-table", dataset: { lgTable: "tau" } },
      head("lg.eval.joint", `τ <small>${t("lg.eval.lagrange")}</small>`, `τ <small>${t("lg.eval.ne")}</small>`, `Rθ̇ <small>${t("lg.eval.friction")}</small>`, `τ − Rθ̇ <small>${t("lg.eval.ne")}</small>`, `Δτ <small>${t("lg.eval.diff")}</small>`, ""),
      el("tbody", {}, ...tauRows));
    const partTable = (key, lgV, neV, symbol) => {
      const rows = [...Array(n).keys()].map((i) => {
        const d = lgV[i] - neV[i];
        maxDiff = Math.max(maxDiff, Math.abs(d));
        return el("tr", {}, el("th", { scope: "row", text: `${i + 1}` }), cell("lg", key, i, lgV[i]), cell("ne", key, i, neV[i]), diffCell(key, i, d));
      });
      return el("table", { class: "lg-table", dataset: { lgTable: key } },
        head("lg.eval.joint", `${symbol} <small>${t("lg.eval.lagrange")}</small>`, `${symbol} <small>${t("lg.eval.ne")}</small>`, `Δ`),
        el("tbody", {}, ...rows));
    };
    let maxM = 0;
    const mRows = lg.mass_matrix.map((row, i) => el("tr", {}, ...row.map((v, j) => {
      const d = v - ne.mass_matrix[i][j];
      maxM = Math.max(maxM, Math.abs(d));
      return el("td", { class: "num", dataset: { lg: "M", joint: String(i), col: String(j), value: String(v), diff: String(d) }, text: sig(v, 5) });
    })));
    maxDiff = Math.max(maxDiff, maxM);
    const mBox = el("div", { class: "lg-m" }, tr("h4", "lg.eval.M", t), el("table", { class: "lg-table lg-matrix", dataset: { lgTable: "M" } }, el("tbody", {}, ...mRows)),
      el("p", { class: "hint", dataset: { diff: "M", value: String(maxM) }, text: `max |ΔM| = ${sci(maxM, 1)}` }));
    const scale = Math.max(1, ...lg.tau.map(Math.abs), ...ne.tau.map(Math.abs));
    const agree = maxDiff <= 1e-9 * scale;
    const sep = listSep();
    const stateText = `θ = (${body.q.map((v) => sig(v, 4)).join(sep)}), θ̇ = (${body.qd.map((v) => sig(v, 4)).join(sep)}), θ̈ = (${body.qdd.map((v) => sig(v, 4)).join(sep)})`;
    this.evalEl.replaceChildren(
      el("div", { class: "card-head" }, tr("h3", "lg.eval.title", t), tr("span", "lg.eval.follow", t, { class: "hint" })),
      el("p", { class: "lg-state", dataset: { lgState: JSON.stringify(body) }, text: stateText }),
      el("div", { class: "lg-eval-grid" },
        tauTable,
        partTable("n", lg.coriolis, ne.coriolis, "n"),
        partTable("g", lg.gravity, ne.gravity, "g"),
        mBox),
      el("p", { class: `lg-verdict ${agree ? "ok" : "bad"}`, dataset: { lgMaxDiff: String(maxDiff), agree: String(agree) } },
        `${t("lg.eval.max", { v: sci(maxDiff, 1) })} — ${agree ? t("lg.eval.agree") : t("lg.eval.disagree", { v: sci(maxDiff, 1) })}`),
      el("p", { class: "hint", text: `${t("lg.friction_note")} ${t("lg.eval.gravity_note")}` }),
    );
    this.evalEl.hidden = false;
  }
}
