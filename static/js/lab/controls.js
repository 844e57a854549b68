// The joint sliders: per joint three rows θ, θ̇, θ̈ (d, ḋ, d̈ for a prismatic joint; q, qd, qdd in
// code), each a range slider (SI values) and a text field (display units: degrees or radians for
// revolute joints, metres for prismatic ones).
//
// Sliders carry the test hooks `data-kind="q|qd|qdd" data-joint="i"` and hold SI values, so a test
// can set them without knowing the unit switch. A typed value is kept exactly, even outside the
// slider's range (the server then explains what is wrong); the slider only shows it clamped.

import { fieldValue, parseNumber } from "../format.js";
import { jointPlain, jointSymbol, jointTex } from "../joints.js";
import { tex } from "../math.js";
import { t } from "../i18n.js";
import { ranges } from "./state.js";

export const KINDS = ["q", "qd", "qdd"];
const DEG = 180 / Math.PI;

/** Display factor and unit label for joint `joint`, quantity `kind`, angle unit `units`. */
export function displayUnit(joint, kind, units) {
  const pow = { q: "", qd: "/s", qdd: "/s²" }[kind];
  if (joint.type === "prismatic") return { factor: 1, unit: `m${pow}`, decimals: kind === "q" ? 4 : 3 };
  if (units === "rad") return { factor: 1, unit: `rad${pow}`, decimals: kind === "q" ? 4 : 3 };
  return { factor: DEG, unit: `°${pow}`, decimals: kind === "q" ? 2 : 1 };
}

export class JointControls {
  /**
   * @param root   container element
   * @param robot  the session's robot record
   * @param state  the lab state (mutated in place)
   * @param notation the notation table (js/notation.js), for the joint variable's symbol
   * @param onChange(kind, i)            called after a valid change
   * @param onInvalid(kind, i, text|null) called for text that is not a number (null: valid again)
   */
  constructor(root, robot, state, notation, { onChange, onInvalid }) {
    this.root = root;
    this.notation = notation;
    this.robot = robot;
    this.state = state;
    this.onChange = onChange;
    this.onInvalid = onInvalid;
    this.rows = []; // rows[i][kind] = {slider, field, unit, label}
    this.build();
  }

  build() {
    this.root.replaceChildren();
    this.robot.joints.forEach((joint, i) => {
      const block = document.createElement("div");
      block.className = "joint";
      block.dataset.jointBlock = String(i);
      const head = document.createElement("div");
      head.className = "joint-head";
      head.innerHTML =
        `<span class="joint-title"></span>` +
        `<span class="jtype" title="${joint.type}">${jointSymbol(joint.type)}</span>` +
        `<span class="joint-name"></span>`;
      head.querySelector(".joint-name").textContent = joint.name || "";
      block.append(head);
      const rows = {};
      const r = ranges(joint);
      for (const kind of KINDS) {
        const row = document.createElement("div");
        row.className = `slider-row kind-${kind}`;
        const label = document.createElement("label");
        label.className = "sym";
        const id = `f-${kind}-${i}`;
        label.htmlFor = id;
        const slider = document.createElement("input");
        slider.type = "range";
        slider.min = String(r[kind][0]);
        slider.max = String(r[kind][1]);
        slider.step = "any";
        slider.dataset.kind = kind;
        slider.dataset.joint = String(i);
        const field = document.createElement("input");
        field.type = "text";
        field.inputMode = "decimal";
        field.autocomplete = "off";
        field.spellcheck = false;
        field.id = id;
        field.className = "num-field";
        field.dataset.field = kind;
        field.dataset.joint = String(i);
        const unit = document.createElement("span");
        unit.className = "unit";
        row.append(label, slider, field, unit);
        block.append(row);
        rows[kind] = { slider, field, unit, label };

        slider.addEventListener("input", () => {
          this.state[kind][i] = Number(slider.value);
          this.showField(kind, i);
          field.classList.remove("invalid");
          this.onInvalid(kind, i, null);
          this.onChange(kind, i);
        });
        field.addEventListener("input", () => {
          const v = parseNumber(field.value);
          if (!Number.isFinite(v)) {
            field.classList.add("invalid");
            field.setAttribute("aria-invalid", "true");
            this.onInvalid(kind, i, field.value);
            return;
          }
          field.classList.remove("invalid");
          field.removeAttribute("aria-invalid");
          this.onInvalid(kind, i, null);
          const { factor } = displayUnit(joint, kind, this.state.units);
          this.state[kind][i] = v / factor;
          slider.value = String(this.state[kind][i]);
          this.onChange(kind, i);
        });
        field.addEventListener("change", () => {
          if (!field.classList.contains("invalid")) this.showField(kind, i);
        });
        field.addEventListener("keydown", (ev) => {
          if (ev.key === "Enter") field.blur();
        });
      }
      this.rows.push(rows);
      this.root.append(block);
    });
    this.relabel();
    this.sync();
  }

  relabel() {
    this.robot.joints.forEach((joint, i) => {
      const block = this.root.children[i];
      block.querySelector(".joint-title").textContent = t("lab.joint", { i: i + 1 });
      for (const kind of KINDS) {
        const { label, slider, field } = this.rows[i][kind];
        tex(label, jointTex(this.notation, kind, i, joint.type), { fallback: jointPlain(this.notation, kind, i, joint.type) });
        const name = `${t("lab.joint", { i: i + 1 })}, ${t(`lab.kind.${kind}`)}`;
        slider.setAttribute("aria-label", name);
        field.setAttribute("aria-label", name);
        label.title = t(`lab.kind.${kind}`);
      }
    });
    this.syncUnits();
  }

  syncUnits() {
    this.robot.joints.forEach((joint, i) => {
      for (const kind of KINDS) this.rows[i][kind].unit.textContent = displayUnit(joint, kind, this.state.units).unit;
    });
  }

  showField(kind, i) {
    const joint = this.robot.joints[i];
    const { factor, decimals } = displayUnit(joint, kind, this.state.units);
    const field = this.rows[i][kind].field;
    field.value = fieldValue(this.state[kind][i] * factor, decimals);
    field.classList.remove("invalid");
    field.removeAttribute("aria-invalid");
  }

  /** Sliders and fields from the state (after presets, the unit switch, a restored link). */
  sync() {
    this.syncUnits();
    this.robot.joints.forEach((_, i) => {
      for (const kind of KINDS) {
        this.rows[i][kind].slider.value = String(this.state[kind][i]);
        this.showField(kind, i);
      }
    });
  }

  /** The text fields currently holding something that is not a number. */
  invalidFields() {
    return this.rows.flatMap((r) => KINDS.map((k) => r[k].field)).filter((f) => f.classList.contains("invalid"));
  }
}
