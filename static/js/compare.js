// /compare: Newton–Euler vs Lagrange (lecture "Vergleich der Ansätze" / "Effizienz der Ansätze").
//
// GET /api/opcounts?n_max=12 → per n the multiplications and additions counted on real runs of the
// app's own Newton–Euler and 4×4-matrix (Uicker–Kahn) Lagrange, the lecture's formulas and measured
// run times. Shown as a table, a log-scale plot (uPlot via shared/plot.js) and the ratio at n = 6 (the
// slide: "Newton–Euler ist 100× effizienter"). The lecture's numbers are the API's (field `lecture`):
// the formulas live in app/dynamics/opcounts.py only.
//
// Test hooks: #cmp-table tbody tr[data-n]; [data-ratio="lecture-mul|lecture-add|app-mul|time"]
// (data-value) in #cmp-ratio; the plot's legend items #cmp-plot [data-series] (see shared/plot.js).

import { initI18n, t, bindLangButtons, apply as applyI18n } from "./i18n.js";
import { registerStrings } from "./modes/shared/strings.js";
import { api } from "./api.js";
import { tex } from "./math.js";
import { loadNotation } from "./notation.js";
import { el } from "./modes/shared/dom.js";
import { fmt, int, sig } from "./format.js";
import { LogPlot } from "./modes/shared/plot.js";

const STRINGS = {
  en: {
    "cmp.crumb": "Newton–Euler vs Lagrange",
    "cmp.back_lab": "← back to the lab",
    "cmp.title": "Newton–Euler and Lagrange: what they compute and what it costs",
    "cmp.intro": "Both methods solve the inverse problem — the joint torques τ for a given motion θ, θ̇, θ̈ — and give the same numbers. They differ in what else they deliver and in the effort.",
    "cmp.ne.title": "Newton–Euler (synthetic method)",
    "cmp.ne.1": "A recursion: velocities and accelerations outwards from the base (outer iteration), forces and moments back inwards to the base (inner iteration).",
    "cmp.ne.2": "Computes all forces and moments f_i, n_i between the links — the loads on every arm element — not only τ.",
    "cmp.ne.3": "Effort O(n), linear in the number of joints: for n = 6 the lecture counts {mul} multiplications and {add} additions.",
    "cmp.ne.use": "Use it for real-time control and simulation, for any number of joints, and whenever the loads of the links matter.",
    "cmp.la.title": "Lagrange (analytic method)",
    "cmp.la.1": "From the energies alone: l = e_kin − e_pot, then τ = d/dt ∂l/∂θ̇ − ∂l/∂θ; easy to set up.",
    "cmp.la.2": "A closed model τ = M(θ)θ̈ + n(θ, θ̇) + g(θ) that can be analysed by hand: which terms couple the joints, how M depends on θ.",
    "cmp.la.3": "Only the joint torques; effort O(n⁴): for n = 6 the lecture counts {mul} multiplications and {add} additions.",
    "cmp.la.use": "Use it for small arms, for analysis and for designing controllers on paper — in this app symbolically up to three joints.",
    "cmp.loading": "The server counts every multiplication and addition of both methods on real runs (the first time takes a few seconds) …",
    "cmp.load_error": "Could not load the counts: {detail}",
    "cmp.ratio.title": "At n = 6 joints, a typical industrial robot",
    "cmp.ratio.lecture": "Lecture's formulas: {la} against {ne} multiplications",
    "cmp.ratio.lecture_add": "additions: {la} against {ne}",
    "cmp.ratio.slide": "the slide: “for typical robots (n = 6 joints) Newton–Euler is 100× more efficient”",
    "cmp.ratio.app": "This app's counted code: {la} against {ne} multiplications",
    "cmp.ratio.time": "Measured run time: {la} against {ne}",
    "cmp.ratio.times": "{r}×",
    "cmp.mul": "multiplications",
    "cmp.add": "additions",
    "cmp.plot.title": "Operations per inverse-dynamics call over the number of joints n",
    "cmp.plot.hint": "Logarithmic scale: a straight line would be exponential growth; Newton–Euler bends flat (linear in n), Lagrange keeps rising (n⁴). Dots: counted on runs of this app's code; dashed: the lecture's formulas.",
    "cmp.plot.x": "number of joints n",
    "cmp.plot.y_mul": "multiplications",
    "cmp.plot.y_add": "additions",
    "cmp.series.ne": "Newton–Euler (this app, counted)",
    "cmp.series.la": "Lagrange 4×4 (this app, counted)",
    "cmp.series.ne_lecture": "Newton–Euler (lecture, O(n))",
    "cmp.series.la_lecture": "Lagrange (lecture, O(n⁴))",
    "cmp.table.title": "Counted on real runs, next to the lecture's formulas",
    "cmp.col.n": "n",
    "cmp.col.ne": "Newton–Euler (this app)",
    "cmp.col.la": "Lagrange 4×4 (this app)",
    "cmp.col.ne_lecture": "Newton–Euler (lecture)",
    "cmp.col.la_lecture": "Lagrange (lecture)",
    "cmp.col.ratio": "Lagrange ÷ Newton–Euler (mult.)",
    "cmp.col.time": "run time per call",
    "cmp.col.mul": "mult.",
    "cmp.col.add": "add.",
    "cmp.col.app": "app",
    "cmp.col.lecture": "lecture",
    "cmp.col.t_ne": "N–E",
    "cmp.col.t_la": "Lagrange",
    "cmp.col.t_pin": "pinocchio",
    "cmp.note.count": "How it is counted: both methods run on a number type that counts every multiplication and addition (a subtraction counts as an addition); the results are checked against pinocchio. Run times are of the ordinary float code (best of several runs), in µs; pinocchio's compiled recursive Newton–Euler for reference.",
    "cmp.note.ne": "This app's Newton–Euler is a general implementation (any joint axis, rotations by Rodrigues' formula, no shortcuts for DH frames), so it does more work per link than the optimised recursion the lecture counts — but it stays linear in n.",
    "cmp.note.la": "The Lagrange code is the textbook 4×4-matrix form (Uicker–Kahn): D_ik = Σ tr(U_jk J_j U_jiᵀ), nothing hoisted out of the sums. The figures are the lecture's (it names no source for them). “Optimisations are possible for both methods” (lecture).",
  },
  de: {
    "cmp.crumb": "Newton–Euler und Lagrange",
    "cmp.back_lab": "← zurück ins Labor",
    "cmp.title": "Newton–Euler und Lagrange: was sie berechnen und was es kostet",
    "cmp.intro": "Beide Verfahren lösen das inverse dynamische Problem – die Stellmomente τ zu einer gegebenen Bewegung θ, θ̇, θ̈ – und liefern dieselben Zahlen. Sie unterscheiden sich darin, was sie sonst noch liefern, und im Aufwand.",
    "cmp.ne.title": "Newton–Euler (synthetische Methode)",
    "cmp.ne.1": "Eine Rekursion: Geschwindigkeiten und Beschleunigungen von der Basis nach außen (äußere Iteration), Kräfte und Momente zurück zur Basis (innere Iteration).",
    "cmp.ne.2": "Berechnet alle Kräfte und Momente f_i, n_i zwischen den Armteilen – die Belastungen der Armelemente – nicht nur τ.",
    "cmp.ne.3": "Aufwand O(n), linear in der Zahl der Gelenke: Für n = 6 zählt die Vorlesung {mul} Multiplikationen und {add} Additionen.",
    "cmp.ne.use": "Für Regelung in Echtzeit und Simulation, für beliebig viele Gelenke und immer dann, wenn die Belastungen der Armteile gefragt sind.",
    "cmp.la.title": "Lagrange (analytische Methode)",
    "cmp.la.1": "Allein aus den Energien: l = e_kin − e_pot, dann τ = d/dt ∂l/∂θ̇ − ∂l/∂θ; einfaches Aufstellen der Gleichungen.",
    "cmp.la.2": "Ein geschlossenes Modell τ = M(θ)θ̈ + n(θ, θ̇) + g(θ), analytisch auswertbar: welche Terme die Gelenke koppeln, wie M von θ abhängt.",
    "cmp.la.3": "Nur die Antriebsmomente; Aufwand O(n⁴): Für n = 6 zählt die Vorlesung {mul} Multiplikationen und {add} Additionen.",
    "cmp.la.use": "Für kleine Arme, für die Analyse und den Reglerentwurf auf Papier – in dieser App symbolisch bis zu drei Gelenken.",
    "cmp.loading": "Der Server zählt jede Multiplikation und Addition beider Verfahren an echten Durchläufen (beim ersten Mal dauert das einige Sekunden) …",
    "cmp.load_error": "Die Zählung konnte nicht geladen werden: {detail}",
    "cmp.ratio.title": "Bei n = 6 Gelenken, einem typischen Industrieroboter",
    "cmp.ratio.lecture": "Formeln der Vorlesung: {la} gegenüber {ne} Multiplikationen",
    "cmp.ratio.lecture_add": "Additionen: {la} gegenüber {ne}",
    "cmp.ratio.slide": "die Folie: „Für typische Roboter (n = 6 Gelenke) ist das Newton-Euler-Verfahren 100× effizienter“",
    "cmp.ratio.app": "Gezählter Code dieser App: {la} gegenüber {ne} Multiplikationen",
    "cmp.ratio.time": "Gemessene Laufzeit: {la} gegenüber {ne}",
    "cmp.ratio.times": "{r}×",
    "cmp.mul": "Multiplikationen",
    "cmp.add": "Additionen",
    "cmp.plot.title": "Rechenoperationen je Aufruf der inversen Dynamik über der Anzahl der Gelenke n",
    "cmp.plot.hint": "Logarithmische Skala: Eine Gerade wäre exponentielles Wachstum; Newton–Euler flacht ab (linear in n), Lagrange steigt weiter (n⁴). Punkte: an Durchläufen des Codes dieser App gezählt; gestrichelt: die Formeln der Vorlesung.",
    "cmp.plot.x": "Anzahl der Gelenke n",
    "cmp.plot.y_mul": "Multiplikationen",
    "cmp.plot.y_add": "Additionen",
    "cmp.series.ne": "Newton–Euler (diese App, gezählt)",
    "cmp.series.la": "Lagrange 4×4 (diese App, gezählt)",
    "cmp.series.ne_lecture": "Newton–Euler (Vorlesung, O(n))",
    "cmp.series.la_lecture": "Lagrange (Vorlesung, O(n⁴))",
    "cmp.table.title": "An echten Durchläufen gezählt, neben den Formeln der Vorlesung",
    "cmp.col.n": "n",
    "cmp.col.ne": "Newton–Euler (diese App)",
    "cmp.col.la": "Lagrange 4×4 (diese App)",
    "cmp.col.ne_lecture": "Newton–Euler (Vorlesung)",
    "cmp.col.la_lecture": "Lagrange (Vorlesung)",
    "cmp.col.ratio": "Lagrange ÷ Newton–Euler (Mult.)",
    "cmp.col.time": "Laufzeit je Aufruf",
    "cmp.col.mul": "Mult.",
    "cmp.col.add": "Add.",
    "cmp.col.app": "App",
    "cmp.col.lecture": "Vorl.",
    "cmp.col.t_ne": "N–E",
    "cmp.col.t_la": "Lagrange",
    "cmp.col.t_pin": "pinocchio",
    "cmp.note.count": "Wie gezählt wird: Beide Verfahren laufen mit einem Zahlentyp, der jede Multiplikation und Addition zählt (eine Subtraktion zählt als Addition); die Ergebnisse werden mit pinocchio geprüft. Die Laufzeiten sind die des gewöhnlichen Gleitkomma-Codes (bester von mehreren Läufen), in µs; pinocchios kompiliertes rekursives Newton–Euler zum Vergleich.",
    "cmp.note.ne": "Das Newton–Euler dieser App ist allgemein gehalten (beliebige Gelenkachsen, Drehungen nach Rodrigues, keine Abkürzungen für DH-Frames) und rechnet je Armteil mehr als die optimierte Rekursion, die die Vorlesung zählt – bleibt aber linear in n.",
    "cmp.note.la": "Der Lagrange-Code ist die Lehrbuchform mit 4×4-Matrizen (Uicker–Kahn): D_ik = Σ tr(U_jk J_j U_jiᵀ), nichts aus den Summen herausgezogen. Die Zahlen sind die der Vorlesung (sie nennt keine Quelle dafür). „Bei beiden Verfahren sind Optimierungen möglich“ (Vorlesung).",
  },
};

const $ = (s) => document.querySelector(s);
const COLOURS = { ne: "#0f5e63", la: "#c05600" };
let rows = null;
let op = "mul";
let plot = null;
let notation = null;

const ratio = (a, b) => (b > 0 ? a / b : NaN);
const times = (r) => (r >= 10 ? Math.round(r).toString() : fmt(r, 1));
const us = (s) => (Number.isFinite(s) ? sig(s * 1e6, 3) : "–");

/** The equation of motion (8.1) from the notation table's parts, and the two methods' cards. */
function renderStatic() {
  const N = notation;
  tex($("#cmp-equation"), `${N.partTex("total")} = ${["inertial", "coriolis", "gravity", "friction"].map((p) => N.partTex(p)).join(" + ")}`, { display: true });
  const lecture = rows?.find((r) => r.n === 6)?.lecture;
  const counts = (key) => {
    const c = lecture?.[key === "ne" ? "newton_euler" : "lagrange"];
    return c ? { mul: int(c.mul), add: int(c.add) } : { mul: "…", add: "…" };
  };
  const card = (key, cls) =>
    el("article", { class: `card cmp-method ${cls}` },
      el("h2", { text: t(`cmp.${key}.title`) }),
      el("ul", {}, ...[1, 2, 3].map((i) => el("li", { text: t(`cmp.${key}.${i}`, i === 3 ? counts(key) : undefined) }))),
      el("p", { class: "cmp-use", text: t(`cmp.${key}.use`) }));
  $("#cmp-methods").replaceChildren(card("ne", "ne"), card("la", "la"));
}

function renderRatio() {
  const box = $("#cmp-ratio");
  const r6 = rows.find((r) => r.n === 6);
  if (!r6) return;
  const lm = ratio(r6.lecture.lagrange.mul, r6.lecture.newton_euler.mul);
  const la = ratio(r6.lecture.lagrange.add, r6.lecture.newton_euler.add);
  const am = ratio(r6.lagrange.mul, r6.newton_euler.mul);
  const sec = r6.seconds || {};
  const tm = ratio(sec.lagrange, sec.newton_euler);
  const big = (key, value, label, sub) =>
    el("div", { class: `cmp-big ${key.startsWith("lecture") ? "lecture" : ""}` },
      el("strong", { dataset: { ratio: key, n: "6", value: String(value) }, text: Number.isFinite(value) ? t("cmp.ratio.times", { r: times(value) }) : "–" }),
      el("span", { class: "cmp-big-label", text: label }),
      sub ? el("span", { class: "cmp-big-sub", text: sub }) : null);
  box.replaceChildren(
    el("h2", { text: t("cmp.ratio.title") }),
    el("div", { class: "cmp-bigs" },
      big("lecture-mul", lm, t("cmp.ratio.lecture", { la: int(r6.lecture.lagrange.mul), ne: int(r6.lecture.newton_euler.mul) }),
        `${t("cmp.ratio.lecture_add", { la: int(r6.lecture.lagrange.add), ne: int(r6.lecture.newton_euler.add) })} (${times(la)}×) · ${t("cmp.ratio.slide")}`),
      big("app-mul", am, t("cmp.ratio.app", { la: int(r6.lagrange.mul), ne: int(r6.newton_euler.mul) })),
      big("time", tm, t("cmp.ratio.time", { la: `${us(sec.lagrange)} µs`, ne: `${us(sec.newton_euler)} µs` }))),
  );
  box.querySelector('[data-ratio="lecture-mul"]').parentElement.dataset.ratioAdd = String(la);
  box.append(el("span", { hidden: true, dataset: { ratio: "lecture-add", n: "6", value: String(la) } }));
}

function series() {
  return [
    { key: "la_lecture", label: t("cmp.series.la_lecture"), color: COLOURS.la, dash: "7 5", width: 1.8, points: rows.map((r) => [r.n, r.lecture.lagrange[op]]) },
    { key: "ne_lecture", label: t("cmp.series.ne_lecture"), color: COLOURS.ne, dash: "7 5", width: 1.8, points: rows.map((r) => [r.n, r.lecture.newton_euler[op]]) },
    { key: "la", label: t("cmp.series.la"), color: COLOURS.la, width: 2.6, markers: true, points: rows.map((r) => [r.n, r.lagrange[op]]) },
    { key: "ne", label: t("cmp.series.ne"), color: COLOURS.ne, width: 2.6, markers: true, points: rows.map((r) => [r.n, r.newton_euler[op]]) },
  ];
}

function renderPlot() {
  if (!rows) return;
  plot ||= new LogPlot($("#cmp-plot"), { title: t("cmp.plot.title") });
  plot.set({ series: series(), xLabel: t("cmp.plot.x"), yLabel: t(op === "mul" ? "cmp.plot.y_mul" : "cmp.plot.y_add") });
  for (const b of document.querySelectorAll("#cmp-op-switch [data-op]")) b.setAttribute("aria-pressed", String(b.dataset.op === op));
}

function renderTable() {
  const table = $("#cmp-table");
  const th = (text, attrs = {}) => el("th", { scope: "col", ...attrs, text });
  const head1 = el("tr", {},
    th(t("cmp.col.n"), { rowspan: "2" }),
    th(t("cmp.col.ne"), { colspan: "2", class: "grp ne" }),
    th(t("cmp.col.la"), { colspan: "2", class: "grp la" }),
    th(t("cmp.col.ne_lecture"), { colspan: "2", class: "grp ne lecture" }),
    th(t("cmp.col.la_lecture"), { colspan: "2", class: "grp la lecture" }),
    th(t("cmp.col.ratio"), { colspan: "2", class: "grp" }),
    th(t("cmp.col.time"), { colspan: "3", class: "grp" }));
  const mulAdd = () => [th(t("cmp.col.mul")), th(t("cmp.col.add"))];
  const head2 = el("tr", {}, ...mulAdd(), ...mulAdd(), ...mulAdd(), ...mulAdd(),
    th(t("cmp.col.app")), th(t("cmp.col.lecture")),
    th(`${t("cmp.col.t_ne")} [µs]`), th(`${t("cmp.col.t_la")} [µs]`), th(`${t("cmp.col.t_pin")} [µs]`));
  const num = (v, key) => el("td", { class: "num", dataset: { col: key, value: String(v) }, text: Number.isFinite(v) ? int(v) : "–" });
  const body = rows.map((r) => {
    const sec = r.seconds || {};
    return el("tr", { dataset: { n: String(r.n) }, class: r.n === 6 ? "highlight" : null },
      el("th", { scope: "row", text: String(r.n) }),
      num(r.newton_euler.mul, "ne-mul"), num(r.newton_euler.add, "ne-add"),
      num(r.lagrange.mul, "la-mul"), num(r.lagrange.add, "la-add"),
      num(r.lecture.newton_euler.mul, "lecture-ne-mul"), num(r.lecture.newton_euler.add, "lecture-ne-add"),
      num(r.lecture.lagrange.mul, "lecture-la-mul"), num(r.lecture.lagrange.add, "lecture-la-add"),
      el("td", { class: "num ratio", dataset: { col: "ratio-app" }, text: `${times(ratio(r.lagrange.mul, r.newton_euler.mul))}×` }),
      el("td", { class: "num ratio", dataset: { col: "ratio-lecture" }, text: `${times(ratio(r.lecture.lagrange.mul, r.lecture.newton_euler.mul))}×` }),
      el("td", { class: "num", dataset: { col: "t-ne", value: String(sec.newton_euler) }, text: us(sec.newton_euler) }),
      el("td", { class: "num", dataset: { col: "t-la", value: String(sec.lagrange) }, text: us(sec.lagrange) }),
      el("td", { class: "num", dataset: { col: "t-pin", value: String(sec.pinocchio_rnea) }, text: us(sec.pinocchio_rnea) }));
  });
  table.replaceChildren(el("thead", {}, head1, head2), el("tbody", {}, ...body));
  $("#cmp-notes").replaceChildren(...["count", "ne", "la"].map((k) => el("p", { class: "hint", text: t(`cmp.note.${k}`) })));
}

function renderAll() {
  renderStatic();
  if (!rows) return;
  renderRatio();
  renderPlot();
  renderTable();
}

function backLink() {
  const from = new URLSearchParams(location.search).get("from");
  // only a path of this app's lab (no other site, no scheme)
  if (from && /^\/lab\/[^/?#]+(\?[^#]*)?$/.test(from)) {
    const a = $("#back-to-lab");
    a.href = from;
    a.hidden = false;
  }
}

async function main() {
  await registerStrings(STRINGS); // first: initI18n() applies the page's data-i18n keys at once
  [notation] = await Promise.all([loadNotation(), initI18n()]);
  applyI18n();
  bindLangButtons();
  backLink();
  document.title = `${t("cmp.crumb")} · RoboDyn Lab`;
  window.addEventListener("robodyn:lang", () => {
    document.title = `${t("cmp.crumb")} · RoboDyn Lab`;
    renderAll();
  });
  for (const b of document.querySelectorAll("#cmp-op-switch [data-op]")) {
    b.addEventListener("click", () => {
      op = b.dataset.op;
      renderPlot();
    });
  }
  renderStatic();
  try {
    rows = await api("/api/opcounts?n_max=12");
  } catch (exc) {
    const st = $("#cmp-status");
    st.removeAttribute("data-i18n");
    st.textContent = t("cmp.load_error", { detail: exc.message || String(exc) });
    st.classList.add("error-line");
    return;
  }
  renderAll();
  document.body.dataset.ready = "1";
}

main().catch((exc) => {
  console.error(exc);
  document.body.append(el("p", { class: "error-line", text: String(exc.message || exc) }));
});
