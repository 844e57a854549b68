// Presentation mode of the lab (issue 11, item 3) and the lab's keyboard shortcuts.
//
// Presentation (P, or the top bar's button): full screen where the browser allows it, the 3D view and
// the torque table large (in another mode: the 3D view and that mode's panel), everything else hidden
// (css/present.css, class `presenting` on <html>). A font scale 1× / 1.5× / 2× (the root font size, so
// every rem of the page follows; the 3D labels follow through the state's overlays.label_scale, drawn
// by the server) and a high-contrast theme (class `contrast`), both kept in
// localStorage["robodyn.present"]. A small bar gives the sequence's position, previous/next, the font
// scale, the contrast and the shortcuts; ? shows the shortcuts (a presenter's clicker sends
// PageUp/PageDown: previous/next state of the lecture sequence).
//
// Test hooks: <html data-present-scale="1|1.5|2">, classes presenting/contrast; #present-bar
// [data-present="prev" | "next" | "pos" | "scale" | "contrast" | "help" | "exit"]; #shortcuts (the ? list);
// window.__robodynPresent = {on(), off(), toggle(), scale(s), contrast(on), state()}.

import { t, getLang, apply as applyI18n } from "../i18n.js";

export const SCALES = [1, 1.5, 2];
const STORE_KEY = "robodyn.present";
const ON_KEY = "robodyn.present.on"; // sessionStorage: a sequence's entry for another robot loads its page

/** The lab's modes in the order of their tabs: keys 1, 2, … choose them. */
const modeTabs = () => [...document.querySelectorAll("#mode-tabs [data-mode]")];

const el = (tag, props = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "dataset") Object.assign(e.dataset, v);
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  e.append(...children.filter((c) => c != null));
  return e;
};

function isTyping(target) {
  return target instanceof HTMLElement && (target.isContentEditable || /^(INPUT|SELECT|TEXTAREA)$/.test(target.tagName));
}

const scaleText = (s) => `${getLang() === "de" ? String(s).replace(".", ",") : s}×`;

function stored() {
  try {
    const v = JSON.parse(localStorage.getItem(STORE_KEY)) || {};
    return { scale: SCALES.includes(v.scale) ? v.scale : 1, contrast: v.contrast === true };
  } catch {
    return { scale: 1, contrast: false };
  }
}

/** The shortcuts: [keys (names of KEY_NAMES or as printed), i18n key of what they do]. */
const SHORTCUTS = [
  [["P"], "keys.present"],
  [["PageDown"], "keys.next"],
  [["PageUp"], "keys.prev"],
  [["Space"], "keys.play"],
  [["← →"], "keys.steps"],
  [["F"], "keys.fit"],
  [["MODES"], "keys.modes"],
  [["+ −"], "keys.scale"],
  [["C"], "keys.contrast"],
  [["Alt+←"], "keys.back"],
  [["?"], "keys.help"],
  [["Esc"], "keys.exit"],
];
/** Key caps as printed on German and English keyboards. */
const KEY_NAMES = {
  de: { PageDown: "Bild↓", PageUp: "Bild↑", Space: "Leertaste", Esc: "Esc", "Alt+←": "Alt+←" },
  en: { PageDown: "Page Down", PageUp: "Page Up", Space: "Space", Esc: "Esc", "Alt+←": "Alt+←" },
};

/**
 * The presentation of one lab page. `host` = {sequence (js/lab/sequence-ui.js SequencePanel),
 * setMode(mode), mode() → current mode, setLabelScale(s) (sends the state with the new label size),
 * fit() → whether the 3D view could be fitted, relayout()}.
 */
export class Presentation {
  constructor(host) {
    this.host = host;
    this.on = false;
    this.fullscreen = false;
    Object.assign(this, stored());
    this.build();
    this.apply();
    document.addEventListener("keydown", (ev) => this.onKey(ev));
    document.addEventListener("fullscreenchange", () => {
      // leaving full screen with the browser's Esc (no keydown reaches the page) ends the presentation
      if (!document.fullscreenElement && this.fullscreen && this.on) this.stop();
      this.fullscreen = Boolean(document.fullscreenElement);
    });
    window.addEventListener("resize", () => (this.on ? this.apply() : null));
    // the table's columns of parts that are not drawn follow the part switches (numbers.js marks them off)
    const thead = document.querySelector("#tau-table");
    if (thead) new MutationObserver(() => this.hideOffColumns()).observe(thead, { subtree: true, attributeFilter: ["class"] });
    // a click into the 3D view (another origin) takes the keyboard: in a presentation give it back, so
    // that the clicker's PageDown still reaches the lab
    window.addEventListener("blur", () => {
      if (this.on) setTimeout(() => document.activeElement?.tagName === "IFRAME" && document.activeElement.blur(), 400);
    });
    host.sequence.onChange((info) => this.renderPos(info));
    this.renderPos(host.sequence.info());
    if (readOn()) this.start(); // full screen needs a key or click: the browser may refuse it here
    window.__robodynPresent = {
      on: () => this.start(),
      off: () => this.stop(),
      toggle: () => this.toggle(),
      scale: (s) => this.setScale(s),
      contrast: (v) => this.setContrast(v),
      state: () => ({ on: this.on, scale: this.scale, contrast: this.contrast, fullscreen: Boolean(document.fullscreenElement) }),
    };
  }

  build() {
    const btn = (present, key, text, onclick) =>
      el("button", { type: "button", class: "btn", dataset: { present, i18nTitle: key, i18nAriaLabel: key }, onclick }, text);
    this.pos = el("span", { class: "present-pos", dataset: { present: "pos" } });
    this.scaleSeg = el(
      "div",
      { class: "seg small", role: "group", dataset: { present: "scale", i18nAriaLabel: "present.scale" } },
      ...SCALES.map((s) => el("button", { type: "button", dataset: { scale: String(s) }, onclick: () => this.setScale(s) })),
    );
    this.contrastBtn = btn("contrast", "present.contrast", "◐", () => this.setContrast(!this.contrast));
    this.bar = el(
      "div",
      { id: "present-bar", class: "present-bar", role: "toolbar", dataset: { i18nAriaLabel: "present.bar" } },
      btn("prev", "seq.prev", "◀", () => this.host.sequence.prev()),
      this.pos,
      btn("next", "seq.next", "▶", () => this.host.sequence.next()),
      this.scaleSeg,
      this.contrastBtn,
      btn("help", "present.help", "?", () => this.toggleHelp()),
      btn("exit", "present.exit", "✕", () => this.stop()),
    );
    this.help = el(
      "div",
      { id: "shortcuts", class: "shortcuts", role: "dialog", "aria-modal": "false", dataset: { i18nAriaLabel: "keys.title" }, hidden: "" },
      el("div", { class: "card" },
        el("h2", { dataset: { i18n: "keys.title" } }),
        (this.keyList = el("dl")),
        el("button", { type: "button", class: "btn", dataset: { i18n: "keys.close" }, onclick: () => this.toggleHelp(false) }),
      ),
    );
    this.renderKeys();
    document.body.append(this.bar, this.help);
    applyI18n(this.bar);
    applyI18n(this.help);
    this.renderPos({ index: -1, count: 0 });
  }

  renderKeys() {
    const names = KEY_NAMES[getLang()] || KEY_NAMES.en;
    const tabs = modeTabs();
    this.keyList.replaceChildren(
      ...SHORTCUTS.flatMap(([keys, what]) =>
        keys[0] === "MODES" // 1 … n and the tabs' own labels
          ? [el("dt", {}, el("kbd", {}, tabs.map((_, i) => i + 1).join(" "))), el("dd", {}, tabs.map((b) => b.textContent.trim()).join(", "))]
          : [el("dt", {}, ...keys.map((k) => el("kbd", {}, names[k] || k))), el("dd", { dataset: { i18n: what } })],
      ),
    );
  }

  relabel() {
    this.renderKeys();
    applyI18n(this.bar);
    applyI18n(this.help);
    this.apply();
  }

  // ---- on / off ------------------------------------------------------------------------------------
  toggle() {
    if (this.on) this.stop();
    else this.start();
  }

  start() {
    if (this.on) return;
    this.on = true;
    writeOn(true);
    const root = document.documentElement;
    if (root.requestFullscreen && !document.fullscreenElement) {
      // may be refused (an iframe without allowfullscreen, no user gesture): the page is large anyway
      root.requestFullscreen({ navigationUI: "hide" }).then(() => (this.fullscreen = true), () => {});
    }
    this.apply();
  }

  stop() {
    if (!this.on) return;
    this.on = false;
    writeOn(false);
    if (document.fullscreenElement && this.fullscreen) document.exitFullscreen().catch(() => {});
    this.fullscreen = false;
    this.toggleHelp(false);
    this.apply();
  }

  setScale(s) {
    if (!SCALES.includes(s)) return;
    this.scale = s;
    this.save();
    this.apply();
  }

  setContrast(on) {
    this.contrast = Boolean(on);
    this.save();
    this.apply();
  }

  save() {
    try {
      localStorage.setItem(STORE_KEY, JSON.stringify({ scale: this.scale, contrast: this.contrast }));
    } catch {
      /* kept for this page only */
    }
  }

  /** Classes, the root font size, the bar's buttons and the 3D labels after any change. */
  apply() {
    const root = document.documentElement;
    root.classList.toggle("presenting", this.on);
    root.classList.toggle("contrast", this.on && this.contrast);
    const scale = this.on ? this.scale : 1;
    root.dataset.presentScale = String(scale);
    // the page's own root size (app.css: larger on wide screens) × the scale: every rem follows
    root.style.fontSize = "";
    if (this.on) root.style.fontSize = `${parseFloat(getComputedStyle(root).fontSize) * scale}px`;
    this.bar.hidden = !this.on;
    for (const b of this.scaleSeg.querySelectorAll("[data-scale]")) {
      b.textContent = scaleText(Number(b.dataset.scale));
      b.setAttribute("aria-pressed", String(Number(b.dataset.scale) === this.scale));
    }
    this.contrastBtn.setAttribute("aria-pressed", String(this.contrast));
    this.host.setLabelScale(scale);
    this.hideOffColumns();
    this.layout();
  }

  /** In the presentation the table shows only the parts drawn in the 3D view. */
  hideOffColumns() {
    const table = document.querySelector("#tau-table");
    if (!table) return;
    let changed = false;
    for (const th of table.querySelectorAll("th.col-part[data-head]")) {
      const hide = this.on && th.classList.contains("off");
      if (th.hidden === hide) continue;
      changed = true;
      th.hidden = hide;
      for (const td of table.querySelectorAll(`td[data-part="${th.dataset.head}"]`)) td.hidden = hide;
    }
    if (changed) this.layout();
  }

  /** Beside or below: the table (or mode panel) where it leaves the 3D view the larger area. */
  layout() {
    const root = document.documentElement;
    root.classList.remove("present-stacked");
    if (!this.on) return;
    const mode = this.host.mode();
    const side = mode === "live" ? document.querySelector("#numbers .card-table") : null;
    if (!side || side.closest("[hidden]")) return; // a mode's panel: beside the 3D view
    const W = window.innerWidth;
    const H = window.innerHeight;
    const w = side.offsetWidth;
    const h = side.offsetHeight;
    if ((W - w) * H < W * (H - h)) root.classList.add("present-stacked");
  }

  renderPos({ index, count, name, entry }) {
    this.pos.textContent = count ? `${index >= 0 ? index + 1 : "–"} / ${count}${entry ? " · " + entry.name : ""}` : t("seq.none");
    this.pos.title = name || "";
    for (const k of ["prev", "next"]) this.bar.querySelector(`[data-present="${k}"]`).disabled = !count;
  }

  toggleHelp(show = this.help.hidden) {
    this.help.hidden = !show;
    if (!show) return;
    this.renderKeys(); // the mode tabs as they are now
    applyI18n(this.help);
    this.help.querySelector("button").focus();
  }

  // ---- keys ------------------------------------------------------------------------------------------
  onKey(ev) {
    if (ev.defaultPrevented || ev.ctrlKey || ev.metaKey || ev.altKey || isTyping(ev.target)) return;
    const key = ev.key;
    const act = (fn) => {
      ev.preventDefault();
      fn();
    };
    const stepping = this.host.sequence.count > 0; // else PageUp/PageDown scroll as always
    if (key === "PageDown" && stepping) act(() => this.host.sequence.next());
    else if (key === "PageUp" && stepping) act(() => this.host.sequence.prev());
    else if (key === "p" || key === "P") act(() => this.toggle());
    else if (key === "?") act(() => this.toggleHelp());
    else if (key === "Escape" && !this.help.hidden) act(() => this.toggleHelp(false));
    else if (key === "Escape" && this.on) act(() => this.stop());
    else if (key === "c" || key === "C") act(() => this.setContrast(!this.contrast));
    else if (key === "+" || key === "=") act(() => this.setScale(SCALES[Math.min(SCALES.length - 1, SCALES.indexOf(this.scale) + 1)]));
    else if (key === "-") act(() => this.setScale(SCALES[Math.max(0, SCALES.indexOf(this.scale) - 1)]));
    else if (key === "f" || key === "F") {
      if (this.host.fit()) ev.preventDefault();
    } else if (/^[1-9]$/.test(key) && modeTabs()[Number(key) - 1]) {
      act(() => this.host.setMode(modeTabs()[Number(key) - 1].dataset.mode));
    }
    else if (key === " " && !(ev.target instanceof HTMLButtonElement)) {
      if (play(this.host.mode())) ev.preventDefault();
    }
  }
}

function readOn() {
  try {
    return sessionStorage.getItem(ON_KEY) === "1";
  } catch {
    return false;
  }
}

function writeOn(on) {
  try {
    if (on) sessionStorage.setItem(ON_KEY, "1");
    else sessionStorage.removeItem(ON_KEY);
  } catch {
    /* this page only */
  }
}

/** Play / pause the current mode through its own button (Newton–Euler `.ne-play`, simulation). */
function play(mode) {
  const panel = document.querySelector(`[data-mode-panel="${mode}"]`);
  if (!panel || panel.hidden) return false;
  const btn =
    panel.querySelector(".ne-play") ||
    panel.querySelector('[data-sim-action="play"]:not(:disabled)') ||
    panel.querySelector('[data-sim-action="pause"]:not(:disabled)');
  if (!btn) return false;
  btn.click();
  return true;
}
