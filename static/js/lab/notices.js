// What the server says about the robot and the state, beside the numbers:
//
// - the state's `warnings` (a `dynamics` message's field, e.g. "joint 3: q = 3.1416 rad is outside the
//   joint's range …"): the server computes the dynamics at any finite state, the joint limits only bound
//   the sliders, so a state from a link or after a simulation shows its numbers and this orange line
//   (`#state-warnings`, one `li[data-warning]` per joint; that joint's q field gets `.beyond-limit`);
// - the robot's `notes` and `warnings` (GET /api/robots/{id}: "joints off the chain locked", "mesh not
//   found", "motor model on" …): a small info button beside the robot's name (`#robot-info`, the count
//   of both, warnings in orange) that opens a list (`#robot-info-pop`, `li[data-kind=note|warning]`).
//
// Texts are the server's (English), in German where js/i18n.js knows the sentence (translateDetail).

import { t, translateDetail } from "../i18n.js";
import { bindPopover, ensureCss } from "../modes/shared/dom.js";

const CSS = "/static/css/notices.css";


function items(list) {
  return Array.isArray(list) ? list.filter((x) => typeof x === "string" && x) : [];
}

export class LabNotices {
  constructor(robot) {
    ensureCss(CSS);
    this.notes = items(robot.notes);
    this.warnings = items(robot.warnings);
    this.state = [];
    this.stateKey = "";
    this.buildLine();
    this.buildInfo();
    this.relabel();
  }

  buildLine() {
    const line = document.createElement("div");
    line.id = "state-warnings";
    line.className = "notice state-warnings";
    line.setAttribute("role", "status");
    line.hidden = true;
    line.innerHTML = `<span class="sw-icon" aria-hidden="true">⚠</span><div><p class="sw-head"></p><ul></ul></div>`;
    const host = document.getElementById("messages") || document.getElementById("numbers")?.parentElement;
    host?.append(line);
    this.line = line;
  }

  buildInfo() {
    const meta = document.getElementById("robot-meta");
    const title = meta?.parentElement;
    const count = this.notes.length + this.warnings.length;
    if (!title || count === 0) return;
    const wrap = document.createElement("span");
    wrap.className = "robot-info-wrap";
    wrap.innerHTML =
      `<button type="button" id="robot-info" class="robot-info" aria-expanded="false" aria-controls="robot-info-pop">` +
      `<span class="ri-i" aria-hidden="true">i</span><span class="ri-count">${count}</span></button>` +
      `<div id="robot-info-pop" class="robot-info-pop" role="dialog" hidden><p class="ri-head"></p><ul></ul></div>`;
    wrap.classList.toggle("has-warnings", this.warnings.length > 0);
    title.append(wrap);
    this.button = wrap.querySelector("button");
    this.pop = wrap.querySelector(".robot-info-pop");
    this.toggle = bindPopover(wrap, this.button, this.pop);
  }

  /** The `warnings` of a `dynamics` message (missing: none). Cheap when nothing changed. */
  showState(warnings) {
    const list = items(warnings);
    const key = list.join("\n");
    if (key === this.stateKey) return;
    this.state = list;
    this.stateKey = key;
    this.renderLine();
  }

  renderLine() {
    const ul = this.line.querySelector("ul");
    ul.replaceChildren(
      ...this.state.map((w) => {
        const li = document.createElement("li");
        li.dataset.warning = w;
        li.textContent = translateDetail(w);
        return li;
      }),
    );
    this.line.querySelector(".sw-head").textContent = t("lab.state_warnings");
    this.line.hidden = this.state.length === 0;
    // the text field of each joint beyond its range is marked too (its slider stops at the limit)
    const beyond = new Map();
    for (const w of this.state) {
      const m = /^joint (\d+): q = /.exec(w);
      if (m) beyond.set(Number(m[1]) - 1, translateDetail(w));
    }
    for (const field of document.querySelectorAll('.num-field[data-field="q"]')) {
      const text = beyond.get(Number(field.dataset.joint));
      field.classList.toggle("beyond-limit", text !== undefined);
      if (text !== undefined) field.title = text;
      else if (field.classList.contains("was-beyond")) field.removeAttribute("title");
      field.classList.toggle("was-beyond", text !== undefined);
    }
  }

  relabel() {
    this.renderLine();
    if (!this.pop) return;
    const n = this.notes.length + this.warnings.length;
    this.button.title = t("lab.robot_info", { n });
    this.button.setAttribute("aria-label", t("lab.robot_info", { n }));
    this.pop.querySelector(".ri-head").textContent = t("lab.robot_info", { n });
    const row = (kind, text) => {
      const li = document.createElement("li");
      li.dataset.kind = kind;
      li.textContent = translateDetail(text);
      return li;
    };
    this.pop
      .querySelector("ul")
      .replaceChildren(...this.warnings.map((w) => row("warning", w)), ...this.notes.map((x) => row("note", x)));
  }
}
