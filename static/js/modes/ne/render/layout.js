// The Newton–Euler stepper's panel: its skeleton (bar, track, equation, result, side boxes), the texts
// that depend on the language only, the play button and the status lines.

import { el } from "../../shared/dom.js";
import { icon } from "./dom.js";
import { SPEEDS } from "../playback.js";
import { EXPORTS } from "../export.js";

/**
 * Build the panel's content. `on` = {action(name), speed(value), jump(k), exportAs(fmt)}; `speed` the
 * initial speed. Returns the elements (`ui`) the renderers fill.
 */
export function buildLayout(panel, on, speed) {
  const act = (name, cls = "btn") => {
    const b = el("button", { type: "button", class: cls, "data-ne-action": name });
    b.addEventListener("click", () => on.action(name));
    return b;
  };
  const u = {};
  u.start = act("start", "btn ne-btn");
  u.prev = act("prev", "btn ne-btn");
  u.next = act("next", "btn primary ne-btn ne-next");
  u.play = act("play", "btn ne-btn ne-play");
  u.speed = el("select", { class: "ne-speed-select", "data-ne-speed": true });
  for (const [s] of SPEEDS) u.speed.append(el("option", { value: s, text: `${s}×` }));
  u.speed.value = speed;
  u.speed.addEventListener("change", () => on.speed(u.speed.value));
  u.speedLabel = el("label", { class: "ne-speed" }, el("span"), u.speed);
  u.jump = el("select", { class: "ne-jump", "data-ne-jump": true });
  u.jump.addEventListener("change", () => on.jump(u.jump.value));
  u.progress = el("span", { class: "ne-progress", "data-ne-progress": true });
  u.preset = act("preset", "chip ne-preset");
  u.exports = EXPORTS.map(([fmt, label]) => {
    const b = el("button", { type: "button", class: "chip ne-export-btn", "data-ne-export": fmt, text: label });
    b.addEventListener("click", () => on.exportAs(fmt));
    return b;
  });
  u.exportLabel = el("span", { class: "ne-export-label" });
  u.live = act("live", "btn ne-live");
  u.track = el("div", { class: "ne-track", role: "group", "data-ne-track": true });
  u.status = el("div", { class: "ne-status", role: "status", hidden: true });
  u.errorLine = el("div", { class: "ne-error", role: "alert", hidden: true });

  u.passLabel = el("span", { class: "ne-pass" });
  u.where = el("span", { class: "ne-whereis" });
  u.qname = el("h3", { class: "ne-qname" });
  u.lectureLabel = el("div", { class: "ne-label" });
  u.eq = el("div", { class: "ne-eq", "data-ne-eq": true });
  u.numLabel = el("div", { class: "ne-label" });
  u.eqNum = el("div", { class: "ne-eq-num", "data-ne-eqnum": true });
  u.resultLabel = el("div", { class: "ne-label" });
  u.result = el("div", { class: "ne-result", "data-ne-result": true });
  u.summary = el("section", { class: "ne-summary", "data-ne-summary": true, hidden: true });
  u.example = el("section", { class: "ne-box ne-example", "data-ne-example": true, hidden: true });
  u.inputs = el("section", { class: "ne-box ne-inputs", "data-ne-inputs": true });
  u.simp = el("section", { class: "ne-box ne-simp", "data-ne-simplification": true, hidden: true });
  u.note = el("section", { class: "ne-box ne-note", "data-ne-slide-note": true, hidden: true });
  u.keys = el("span", { class: "ne-keys" });

  u.main = el(
    "div",
    { class: "ne-main" },
    el("header", { class: "ne-head" }, u.passLabel, u.where, u.qname),
    u.lectureLabel,
    u.eq,
    u.result,
    u.summary,
    u.numLabel,
    u.eqNum,
  );
  u.exportBox = el(
    "section",
    { class: "ne-box ne-export" },
    el("h4", {}, u.exportLabel),
    el("div", { class: "ne-export-btns" }, ...u.exports),
  );
  u.root = el(
    "div",
    { class: "ne", "data-ne": true },
    el(
      "div",
      { class: "ne-top" },
      el(
        "div",
        { class: "ne-bar" },
        el("div", { class: "ne-nav" }, u.start, u.prev, u.next, u.play, u.speedLabel),
        el("div", { class: "ne-at" }, u.jump),
        el("div", { class: "ne-tools" }, u.live),
      ),
      el("div", { class: "ne-trackrow" }, u.track, el("div", { class: "ne-count" }, u.progress, u.keys)),
    ),
    u.status,
    u.errorLine,
    el(
      "div",
      { class: "ne-body" },
      u.main,
      el("aside", { class: "ne-side" }, el("div", { class: "ne-side-in" }, u.example, u.note, u.simp, u.inputs, u.exportBox)),
    ),
  );
  panel.classList.add("ne-panel");
  panel.replaceChildren(u.root);
  return u;
}

/** The texts that depend on the language only. */
export function relabelLayout(u, t) {
  const label = (b, key, name, iconAfter = false) => {
    b.replaceChildren();
    const tx = el("span", { class: "ne-btn-text", text: t(key) });
    b.append(...(iconAfter ? [tx, icon(name)] : [icon(name), tx]));
    b.title = t(`${key}_title`);
    b.setAttribute("aria-label", t(key)); // narrow screens show the icon only
  };
  label(u.start, "ne.start", "start");
  label(u.prev, "ne.prev", "prev");
  label(u.next, "ne.next", "next", true);
  label(u.live, "ne.live", "live");
  u.preset.textContent = t("ne.example.preset");
  u.preset.title = t("ne.example.preset_title");
  u.speedLabel.firstChild.textContent = t("ne.speed");
  u.speedLabel.title = t("ne.speed_title");
  u.jump.setAttribute("aria-label", t("ne.jump"));
  u.jump.title = t("ne.jump");
  u.exportLabel.textContent = t("ne.export");
  for (const b of u.exports) b.title = t("ne.export_title", { fmt: b.textContent });
  u.keys.textContent = t("ne.keys_hint");
  u.track.setAttribute("aria-label", t("ne.jump"));
  u.lectureLabel.textContent = t("ne.lecture_eq");
  u.numLabel.textContent = t("ne.numbers_eq");
}

export function renderPlay(u, playing, t) {
  const key = playing ? "ne.pause" : "ne.play";
  u.play.replaceChildren(icon(playing ? "pause" : "play"), el("span", { class: "ne-btn-text", text: t(key) }));
  u.play.setAttribute("aria-label", t(key));
  u.play.setAttribute("aria-pressed", String(playing));
  u.play.title = t(key);
}

/** "Loading" / "waiting for the connection" until the list is there; the server's error in red. */
export function renderStatus(u, { loaded, open, error }, t) {
  const text = loaded ? null : t(open ? "ne.loading" : "ne.waiting");
  u.status.hidden = text == null;
  if (text != null) u.status.textContent = text;
  u.errorLine.hidden = !error;
  if (error) u.errorLine.textContent = t("ne.error", { detail: error });
  u.root.classList.toggle("stale", Boolean(error));
}
