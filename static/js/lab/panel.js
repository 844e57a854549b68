// The lab's side panel besides the sliders: pose presets, the unit switch, the model switches (gravity,
// friction, tool load f_N/n_N), which torque parts are drawn, and the legend of the bar chart. Part
// names, colours and labels come from the notation table (lab.notation, static/notation.json).

import { t, getLang, apply as applyI18n } from "../i18n.js";
import { parseNumber } from "../format.js";
import { KINDS } from "./controls.js";
import { clamp, ranges } from "./state.js";
import { buildExportHtml } from "./export_html.js";
import { buildExportView } from "./export_view.js";

const $ = (sel) => document.querySelector(sel);

// the lab page's pieces the panel works with (set by buildPanel)
let lab;
let send;
let writeUrl;
let setInputError;

/** Build the panel. `host` = {lab, send(), writeUrl(), setInputError(key, text|null)} of lab.js. */
export function buildPanel(host) {
  ({ lab, send, writeUrl, setInputError } = host);
  buildPresets();
  buildUnits();
  buildModelToggles();
  buildPartChecks();
  relabelPartChecks();
  renderLegend();
  buildExportHtml(lab);
  buildExportView(lab);
}

/** The texts of the panel that lab.html's data-i18n does not cover, after a language change. */
export function relabelPanel() {
  renderLegend();
  relabelPartChecks();
  relabelToolLegend();
  relabelPoses();
}

/** A pose's label in the current language (the robot file's `[pose_names]`, via `pose_names`). */
function poseLabel(name) {
  return lab.robot.pose_names?.[name]?.[getLang()] ?? name;
}

function relabelPoses() {
  for (const b of document.querySelectorAll("#presets [data-pose]")) b.textContent = poseLabel(b.dataset.pose);
}

function buildPresets() {
  const box = $("#presets");
  box.replaceChildren();
  const add = (labelKeyOrText, title, fn, isKey = true) => {
    const b = document.createElement("button");
    b.type = "button";
    b.className = "chip";
    if (isKey) b.dataset.i18n = labelKeyOrText;
    b.textContent = isKey ? t(labelKeyOrText) : labelKeyOrText;
    if (title) b.dataset.i18nTitle = title;
    b.addEventListener("click", () => {
      fn();
      lab.controls.sync();
      for (const k of KINDS) lab.robot.joints.forEach((_, i) => setInputError(`${k}:${i}`, null));
      send();
    });
    box.append(b);
    return b;
  };
  const joints = lab.robot.joints;
  add("lab.preset.zero", "lab.preset.zero_title", () => {
    lab.state.q = joints.map((j) => clamp(0, ranges(j).q));
  }).dataset.preset = "zero";
  for (const [name, q] of Object.entries(lab.robot.poses || {})) {
    if (name === "zero" || !Array.isArray(q) || q.length !== joints.length) continue; // "zero" has its own button
    const b = add(poseLabel(name), null, () => (lab.state.q = q.slice()), false);
    b.dataset.preset = name;
    b.dataset.pose = name;
  }
  add("lab.preset.random", "lab.preset.random_title", () => {
    lab.state.q = joints.map((j) => {
      const [lo, hi] = ranges(j).q;
      return lo + Math.random() * (hi - lo);
    });
  }).dataset.preset = "random";
  add("lab.preset.rest", "lab.preset.rest_title", () => {
    lab.state.qd = joints.map(() => 0);
    lab.state.qdd = joints.map(() => 0);
  }).dataset.preset = "rest";
  applyI18n(box);
}

function buildUnits() {
  const sw = $("#units-switch");
  sw.hidden = !lab.robot.joints.some((j) => j.type !== "prismatic");
  const sync = () => {
    for (const b of sw.querySelectorAll("[data-units]")) b.setAttribute("aria-pressed", String(b.dataset.units === lab.state.units));
  };
  for (const b of sw.querySelectorAll("[data-units]")) {
    b.addEventListener("click", () => {
      lab.state.units = b.dataset.units;
      sync();
      lab.controls.sync();
      writeUrl();
    });
  }
  sync();
}

/** The switches, tool-load fields, drawn parts and units from the state (a mode or a link changed it). */
export function syncModelToggles() {
  $("#gravity-on").checked = lab.state.gravity_on;
  $("#friction-on").checked = lab.state.friction_on;
  $("#frames-on").checked = lab.state.frames;
  $("#vectors-on").checked = lab.state.vectors;
  for (const input of document.querySelectorAll("#part-checks [data-part-toggle]")) {
    input.checked = lab.state.parts.includes(input.dataset.partToggle);
  }
  for (const b of document.querySelectorAll("#units-switch [data-units]")) {
    b.setAttribute("aria-pressed", String(b.dataset.units === lab.state.units));
  }
  renderLegend();
  for (const input of document.querySelectorAll("#fN input, #nN input")) {
    input.value = String(lab.state[input.dataset.field][Number(input.dataset.index)]);
    input.classList.remove("invalid");
  }
}

function buildModelToggles() {
  const g = $("#gravity-on");
  const f = $("#friction-on");
  g.checked = lab.state.gravity_on;
  f.checked = lab.state.friction_on;
  g.addEventListener("change", () => {
    lab.state.gravity_on = g.checked;
    send();
  });
  f.addEventListener("change", () => {
    lab.state.friction_on = f.checked;
    send();
  });
  const n = lab.robot.dof;
  for (const [id, key] of [
    ["#fN", "fN"],
    ["#nN", "nN"],
  ]) {
    const box = $(id);
    ["x", "y", "z"].forEach((axis, k) => {
      const wrap = document.createElement("label");
      wrap.className = "vec-field";
      const span = document.createElement("span");
      span.textContent = axis;
      const input = document.createElement("input");
      input.type = "text";
      input.inputMode = "decimal";
      input.className = "num-field";
      input.dataset.field = key;
      input.dataset.index = String(k);
      input.value = String(lab.state[key][k]);
      input.addEventListener("input", () => {
        const v = parseNumber(input.value);
        const errKey = `${key}:${k}`;
        if (!Number.isFinite(v)) {
          input.classList.add("invalid");
          setInputError(errKey, t("error.not_number", { field: `${key === "fN" ? "f_N" : "n_N"},${axis}`, value: input.value }));
          return;
        }
        input.classList.remove("invalid");
        setInputError(errKey, null);
        lab.state[key][k] = v;
        send();
      });
      wrap.append(span, input);
      box.append(wrap);
    });
  }
  relabelToolLegend();
}

function relabelToolLegend() {
  $("#tool-legend").textContent = t("lab.tool_load", { n: `{${lab.robot.dof}}` });
}

function buildPartChecks() {
  const box = $("#part-checks");
  box.replaceChildren();
  const order = lab.notation.PART_ORDER;
  for (const part of order) {
    const label = document.createElement("label");
    label.className = "part-check";
    label.style.setProperty("--part", lab.notation.COLOURS[part]);
    const input = document.createElement("input");
    input.type = "checkbox";
    input.dataset.partToggle = part;
    input.checked = lab.state.parts.includes(part);
    const sw = document.createElement("span");
    sw.className = "swatch";
    const text = document.createElement("span");
    text.className = "part-name";
    text.dataset.partName = part;
    label.append(input, sw, text);
    input.addEventListener("change", () => {
      lab.state.parts = order.filter((p) => box.querySelector(`[data-part-toggle="${p}"]`).checked);
      if (lab.numbers.last) lab.numbers.update(lab.numbers.last, lab.state.parts);
      renderLegend();
      send();
    });
    box.append(label);
  }
  for (const [id, key] of [
    ["#frames-on", "frames"],
    ["#vectors-on", "vectors"],
  ]) {
    const el = $(id);
    el.checked = lab.state[key];
    el.addEventListener("change", () => {
      lab.state[key] = el.checked;
      send();
    });
  }
}

/** The part switches' names in the current language (notation.json parts[].name). */
function relabelPartChecks() {
  for (const el of document.querySelectorAll("#part-checks [data-part-name]")) {
    setBreakableText(el, lab.notation.parts[el.dataset.partName].name[getLang()]);
  }
}

/** Text that may wrap after a "/" (a <wbr>), never inside a word: "Coriolis/|centrifugal". */
function setBreakableText(el, text) {
  const pieces = text.split("/");
  el.replaceChildren(...pieces.flatMap((p, i) => (i ? ["/", document.createElement("wbr"), p] : [p])));
}

export function renderLegend() {
  const box = $("#bars-legend");
  box.replaceChildren(
    ...lab.state.parts.map((p) => {
      const s = document.createElement("span");
      s.className = "legend-item";
      s.style.setProperty("--part", lab.notation.COLOURS[p]);
      s.innerHTML = `<span class="swatch"></span>`;
      s.append(document.createTextNode(lab.notation.partLabel(p, getLang())));
      return s;
    }),
  );
}
