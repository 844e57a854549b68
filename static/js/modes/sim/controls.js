// The simulation's controls: transport (play, pause, reset, time, status), speed, dt, integrator and
// the switches; the torque source with its formula, target pose and gains; the constant torques.
// Every control calls back into the mode (`m`, sim.js); this file only builds and syncs them.
//
// Test hooks: [data-sim-action="play|pause|reset|take|from-g"], [data-sim-setting="<key>"],
// [data-method], [data-joint] (torque plot's joint), [data-sim-tau] / [data-sim-tau-field] (constant
// torques), [data-sim="t"] (data-value: simulated time in s), [data-sim="status"] (data-status:
// ready | playing | paused | error), [data-sim="error"].

import { t } from "../../i18n.js";
import { localize, parseNumber } from "../../format.js";
import { tex } from "../../math.js";
import { el, tr } from "../shared/dom.js";
import { SOURCES, SOURCE_TEX, METHODS, LIMIT_MODES, isControl, langTex, offered } from "./settings.js";

const button = (action, icon, key, onclick, extra = {}) =>
  el("button", { type: "button", class: "btn", dataset: { simAction: action }, onclick, ...extra },
    el("span", { class: "ico", "aria-hidden": "true", text: icon }), tr("span", key, t));

const field = (key, control) => el("label", { class: "sim-field" }, tr("span", key, t, { class: "sim-field-label" }), control);

/** Play, pause, reset, the clock and the run's settings. Sets m.btnPlay, m.tEl, m.speedSel, … */
export function buildTransport(m) {
  const s = m.settings;
  const { dts, speeds } = offered(m.api.session?.limits);
  m.btnPlay = button("play", "▶", "sim.play", () => m.play(), { class: "btn primary" });
  m.btnPause = button("pause", "❚❚", "sim.pause", () => m.pause());
  m.btnReset = button("reset", "⟲", "sim.reset", () => m.reset(), { title: t("sim.reset_title") });
  m.btnReset.dataset.i18nTitle = "sim.reset_title";
  m.tEl = el("span", { class: "sim-time", dataset: { sim: "t", value: "0" }, text: "t = 0.000 s" });
  m.statusEl = el("span", { class: "sim-status", dataset: { sim: "status", status: "ready" }, role: "status" });
  m.speedSel = el("select", { dataset: { simSetting: "speed" }, onchange: () => m.change({ speed: Number(m.speedSel.value) }) },
    ...speeds.map((v) => el("option", { value: String(v), text: `${v}×`, selected: v === s.speed })));
  m.dtSel = el("select", { dataset: { simSetting: "dt" }, onchange: () => m.change({ dt: Number(m.dtSel.value) }) },
    ...dts.map((v) => el("option", { value: String(v), text: `${v * 1000} ms`, selected: v === s.dt })));
  m.methodSeg = el("div", { class: "seg small", role: "group", dataset: { simSetting: "method" } },
    ...METHODS.map((k) => el("button", {
      type: "button", dataset: { method: k, i18n: `sim.method.${k}` }, "aria-pressed": String(k === s.method), text: t(`sim.method.${k}`),
      onclick: () => m.change({ method: k }),
    })));
  m.limitsSeg = el("div", { class: "seg small", role: "group", dataset: { simSetting: "limits" } },
    ...LIMIT_MODES.map((k) => el("button", {
      type: "button", dataset: { limits: k, i18n: `sim.limits.${k}`, i18nTitle: `sim.limits.${k}_title` },
      "aria-pressed": String(k === s.limits), text: t(`sim.limits.${k}`), title: t(`sim.limits.${k}_title`),
      onclick: () => m.change({ limits: k }),
    })));
  m.stopEl = el("span", { class: "sim-stop", dataset: { sim: "stop" }, role: "status", hidden: true });
  const sw = (key, label) => {
    const input = el("input", { type: "checkbox", dataset: { simSetting: key } });
    input.checked = s[key];
    input.addEventListener("change", () => m.change({ [key]: input.checked }));
    return [input, el("label", { class: "switch" }, input, el("span", { class: "track" }), tr("span", label, t))];
  };
  const [g, gLabel] = sw("gravity_on", "sim.gravity");
  const [f, fLabel] = sw("friction_on", "sim.friction");
  m.gravitySw = g;
  m.frictionSw = f;
  return el("div", { class: "sim-bar" },
    el("div", { class: "sim-transport" }, m.btnPlay, m.btnPause, m.btnReset),
    el("div", { class: "sim-clock" }, m.tEl, m.statusEl, m.stopEl),
    field("sim.speed", m.speedSel), field("sim.dt", m.dtSel),
    el("div", { class: "sim-field" }, tr("span", "sim.method", t, { class: "sim-field-label" }), m.methodSeg),
    el("div", { class: "sim-field" }, tr("span", "sim.limits", t, { class: "sim-field-label" }), m.limitsSeg),
    el("div", { class: "sim-switches" }, gLabel, fLabel));
}

/** The torque source, its formula, the target pose and the gains. */
export function buildSource(m) {
  const s = m.settings;
  m.sourceSel = el("select", { dataset: { simSetting: "source" }, onchange: () => m.change({ kind: m.sourceSel.value }) },
    ...SOURCES.map((k) => el("option", { value: k, dataset: { i18n: `sim.source.${k}` }, text: t(`sim.source.${k}`), selected: k === s.kind })));
  m.formula = el("span", { class: "sim-formula" });
  m.targetSel = el("select", { dataset: { simSetting: "target" }, onchange: () => m.onTarget(m.targetSel.value) });
  const take = el("button", { type: "button", class: "btn small-btn", dataset: { simAction: "take", i18nTitle: "sim.target.take_title" }, title: t("sim.target.take_title"), onclick: () => m.onTarget("__sliders") },
    tr("span", "sim.target.take", t));
  m.kpField = el("input", { type: "text", inputmode: "decimal", class: "num-field gain", dataset: { simSetting: "kp" } });
  m.kdField = el("input", { type: "text", inputmode: "decimal", class: "num-field gain", dataset: { simSetting: "kd" } });
  for (const [f, key] of [[m.kpField, "kp"], [m.kdField, "kd"]]) {
    f.addEventListener("input", () => {
      const v = parseNumber(f.value);
      const bad = !Number.isFinite(v) || v < 0;
      f.classList.toggle("invalid", bad);
      m.setInvalid(`gain:${key}`, bad ? t("sim.invalid", { field: key === "kp" ? "K_p" : "K_d", value: f.value }) : null);
      if (bad) return;
      s.gains[s.kind][key] = v;
      m.laterSetting("gains", 150);
    });
  }
  m.gainUnit = el("span", { class: "hint sim-gain-unit" });
  m.targetBox = el("div", { class: "sim-field sim-target" }, tr("span", "sim.target", t, { class: "sim-field-label" }), el("div", { class: "sim-row" }, m.targetSel, take));
  m.gainsBox = el("div", { class: "sim-field sim-gains" }, tr("span", "sim.gains", t, { class: "sim-field-label" }),
    el("div", { class: "sim-row" }, el("span", { class: "tex-label", dataset: { tex: "K_p" } }), m.kpField, el("span", { class: "tex-label", dataset: { tex: "K_d" } }), m.kdField, m.gainUnit));
  return el("div", { class: "sim-bar sim-source" },
    field("sim.source", m.sourceSel),
    el("div", { class: "sim-field" }, el("span", { class: "sim-field-label", html: "&nbsp;" }), m.formula),
    m.targetBox, m.gainsBox, tr("p", "sim.start_hint", t, { class: "hint sim-start-hint" }));
}

/** A slider and a text field per joint for the constant torques; "= g(q) now" fills them. */
export function buildConstant(m) {
  const s = m.settings;
  m.constSetters = [];
  m.constFields = [];
  const rows = m.robot.joints.map((j, i) => {
    const pris = j.type === "prismatic";
    const lim = Math.min(Number.isFinite(j.effort) && j.effort > 0 ? j.effort : 100, pris ? 200 : 100);
    const slider = el("input", { type: "range", min: String(-lim), max: String(lim), step: "any", value: "0", dataset: { simTau: String(i) } });
    const fieldEl = el("input", { type: "text", inputmode: "decimal", class: "num-field", value: "0", dataset: { simTauField: String(i) } });
    const set = (v, from = null) => {
      s.tau[i] = v;
      if (from !== slider) slider.value = String(Math.max(-lim, Math.min(lim, v)));
      if (from !== fieldEl) fieldEl.value = localize(String(Number(v.toFixed(3))));
      fieldEl.classList.remove("invalid");
      if (from !== fieldEl) m.setInvalid(`tau:${i}`, null);
      m.laterSetting("tau", 120);
    };
    slider.addEventListener("input", () => set(Number(slider.value), slider));
    fieldEl.addEventListener("input", () => {
      const v = parseNumber(fieldEl.value);
      const bad = !Number.isFinite(v);
      fieldEl.classList.toggle("invalid", bad);
      m.setInvalid(`tau:${i}`, bad ? t("sim.invalid", { field: `τ${i + 1}`, value: fieldEl.value }) : null);
      if (!bad) set(v, fieldEl);
    });
    m.constSetters[i] = set;
    m.constFields[i] = fieldEl;
    const symbol = el("span", { class: "sym" });
    tex(symbol, `\\tau_{${i + 1}}`);
    return el("div", { class: "sim-const-row" }, symbol, slider, fieldEl, el("span", { class: "unit", text: m.N.unit("tau", pris) }));
  });
  const fromG = el("button", { type: "button", class: "btn small-btn", dataset: { simAction: "from-g", i18nTitle: "sim.const.from_g_title" }, title: t("sim.const.from_g_title"),
    onclick: () => m.constFromGravity() }, tr("span", "sim.const.from_g", t));
  m.constBox = el("div", { class: "sim-const", hidden: true },
    el("div", { class: "sim-const-head" }, tr("span", "sim.const", t, { class: "sim-field-label" }), fromG),
    el("div", { class: "sim-const-grid" }, ...rows));
  return m.constBox;
}

/** The target list: the robot's poses and "the sliders' pose (as taken)". */
export function fillTargets(m) {
  const s = m.settings;
  const opts = Object.entries(m.robot.poses || {})
    .filter(([, q]) => Array.isArray(q) && q.length === m.n)
    .map(([name]) => el("option", { value: name, text: name, selected: s.target === name }));
  opts.push(el("option", { value: "__sliders", text: t("sim.target.sliders"), selected: s.target === "__sliders" }));
  m.targetSel.replaceChildren(...opts);
}

/** Show the boxes the chosen source needs, its gains and its formula. */
export function syncSource(m) {
  const s = m.settings;
  const ctl = isControl(s.kind);
  m.targetBox.hidden = !ctl;
  m.gainsBox.hidden = !ctl;
  m.constBox.hidden = s.kind !== "constant";
  if (ctl) {
    m.kpField.value = String(s.gains[s.kind].kp);
    m.kdField.value = String(s.gains[s.kind].kd);
    for (const f of [m.kpField, m.kdField]) f.classList.remove("invalid");
    m.setInvalid("gain:kp", null);
    m.setInvalid("gain:kd", null);
    m.gainUnit.textContent = t(`sim.gain_unit.${s.kind}`);
  }
  tex(m.formula, langTex(SOURCE_TEX[s.kind]));
}

/** The pressed state of the integrator and joint buttons. */
export function syncSeg(m, tauJoint) {
  for (const b of m.methodSeg.querySelectorAll("[data-method]")) b.setAttribute("aria-pressed", String(b.dataset.method === m.settings.method));
  for (const b of m.limitsSeg.querySelectorAll("[data-limits]")) b.setAttribute("aria-pressed", String(b.dataset.limits === m.settings.limits));
  for (const b of m.jointSeg.querySelectorAll("[data-joint]")) b.setAttribute("aria-pressed", String(Number(b.dataset.joint) === tauJoint));
}
