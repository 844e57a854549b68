// The lab's Newton–Euler mode: the lecture's recursion one equation at a time (docs/LAB_PROTOCOL.md,
// "Newton–Euler stepper").
//
// The page sends {type: "stepper", <state fields>, step: k} over the lab websocket; the server answers
// with the summary and colours, and with the whole list of equation records whenever the state changed
// (kept here in `eqs`), and draws equation k in the 3D view (bold arrow at its anchor, the earlier
// results of the pass faint, the link being computed tinted). Leaving the mode sends step: null.
//
// Test hooks: window.__robodynStepper = {step, id, key, result, count, seq, state, synced} after each
// render; the result cells carry data-value (full precision, SI).

import { addStrings, getLang } from "/static/js/i18n.js";
import { tex } from "/static/js/math.js";
import { STRINGS } from "./ne/strings.js";
import { fmt4, guessIndex, parseKey, plainSymbol, sci, stepKey, sub, texRow, texValue } from "./ne/steps.js";

addStrings(STRINGS);

/** Seconds per step while playing, by speed. */
const SPEEDS = [
  ["0.5", 4],
  ["1", 2],
  ["2", 1],
  ["4", 0.5],
];
const EXPORTS = [
  ["csv", "CSV"],
  ["json", "JSON"],
  ["latex", "LaTeX"],
];
/** The preset "the lecture's example" for lecture-2link: s₁ = ½, θ̇₁²a₁ = 1, θ̈₁a₁ = 2. */
const LECTURE_PRESET = { q: [Math.PI / 6, Math.PI / 2], qd: [1, 0], qdd: [2, 0] };
const SUMMARY_TOL = 1e-9;

let current = null;
let stringsReady = null;
let generation = 0; // a deactivate() while activate() still loads its CSS cancels that activation

export async function activate(api, panel) {
  const gen = ++generation;
  current?.destroy({ leave: false });
  current = null;
  await Promise.all([ensureCss(), ensureStrings()]);
  if (gen !== generation) return;
  const stepper = new Stepper(api, panel);
  current = stepper;
  await stepper.start();
}

export function deactivate() {
  generation += 1;
  current?.destroy({ leave: true });
  current = null;
}

// ---- setup ------------------------------------------------------------------------------------------
function ensureCss() {
  let link = document.querySelector("link[data-ne-css]");
  if (link) return Promise.resolve();
  link = document.createElement("link");
  link.rel = "stylesheet";
  link.href = "/static/css/ne.css";
  link.dataset.neCss = "";
  const loaded = new Promise((resolve) => {
    link.addEventListener("load", resolve, { once: true });
    link.addEventListener("error", resolve, { once: true });
    setTimeout(resolve, 3000);
  });
  document.head.append(link);
  return loaded;
}

/**
 * addStrings() creates a language's dictionary; i18n.js then believes that language is loaded and
 * would not fetch its JSON when the user switches to it. So both dictionaries are merged in here
 * together with this mode's strings (the files are cached; the values are the same).
 */
function ensureStrings() {
  stringsReady ||= Promise.all(
    ["de", "en"].map(async (lang) => {
      try {
        const res = await fetch(`/static/i18n/${lang}.json`);
        if (res.ok) addStrings({ [lang]: { ...(await res.json()), ...STRINGS[lang] } });
      } catch {
        /* offline: this mode's own strings are there already */
      }
    }),
  );
  return stringsReady;
}

function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v == null || v === false) continue;
    if (k === "class") node.className = v;
    else if (k === "text") node.textContent = v;
    else if (k.startsWith("data-") || k.startsWith("aria-") || k === "role" || k === "title" || k === "type") {
      node.setAttribute(k, v === true ? "" : v);
    } else node[k] = v;
  }
  node.append(...children.filter((c) => c != null));
  return node;
}

function texEl(tag, source, { display = false, cls = "" } = {}) {
  const node = el(tag, { class: cls });
  tex(node, source, { display });
  return node;
}

/** Small inline SVG icons (the system fonts of lecture-hall PCs lack ⏮ ⏵ ⏸). */
const ICONS = {
  start: "M5 4h2.4v16H5zM20 4v16L8.5 12z",
  prev: "M18 4v16L6 12z",
  next: "M6 4v16l12-8z",
  play: "M7 4v16l13-8z",
  pause: "M6 4h4.5v16H6zM13.5 4H18v16h-4.5z",
  live: "M10 5 3 12l7 7v-4.5c5 0 8.5 1.5 11 5.5-1-5.5-4-10-11-11z",
};

function icon(name) {
  const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
  svg.setAttribute("viewBox", "0 0 24 24");
  svg.setAttribute("class", "ne-icon");
  svg.setAttribute("aria-hidden", "true");
  const path = document.createElementNS("http://www.w3.org/2000/svg", "path");
  path.setAttribute("d", ICONS[name]);
  path.setAttribute("fill", "currentColor");
  svg.append(path);
  return svg;
}

function isTyping(target) {
  return target instanceof HTMLElement && (target.isContentEditable || /^(INPUT|SELECT|TEXTAREA)$/.test(target.tagName));
}

// ---- the stepper -------------------------------------------------------------------------------------
class Stepper {
  constructor(api, panel) {
    this.api = api;
    this.panel = panel;
    this.n = api.robot.dof;
    this.eqs = null; // the server's equation records for eqState
    this.steps = []; // [{e, k}]: records with a pass (k = index into eqs, as the server counts)
    this.eqSeq = null;
    this.eqState = null;
    this.colours = {};
    this.summary = null;
    this.example = null;
    this.error = null;
    this.sent = new Map(); // seq → the state fields sent
    this.lastSent = -1;
    this.lastReply = -1;
    this.awaiting = null; // {seq, at} of the newest message without an answer yet
    this.stateDirty = false;
    this.playing = false;
    this.speed = "1";
    this.timer = null;
    this.destroyed = false;
    const key = parseKey(new URLSearchParams(location.search).get("step"));
    this.wanted = key; // a deep link's step until the list is known
    this.step = guessIndex(key, this.n) ?? 0;
    this.cleanups = [];
    this.build();
  }

  async start() {
    const off = [
      this.api.on("stepper", (m) => this.onReply(m)),
      this.api.on("error", (m) => this.onError(m)),
      this.api.onStateChange(() => this.onState()),
    ];
    this.cleanups.push(...off);
    const onKey = (ev) => this.onKey(ev);
    const onLang = () => this.relabel();
    const onResize = () => this.fitEquations();
    document.addEventListener("keydown", onKey);
    window.addEventListener("robodyn:lang", onLang);
    window.addEventListener("resize", onResize);
    this.cleanups.push(
      () => document.removeEventListener("keydown", onKey),
      () => window.removeEventListener("robodyn:lang", onLang),
      () => window.removeEventListener("resize", onResize),
    );
    this.watchConnection();
    this.relabel();
    await this.connected;
    if (this.destroyed) return;
    this.request({ full: true });
    this.watchViewer();
  }

  /**
   * The server draws a step only while a viewer is attached and does not redraw the stepper when the
   * viser client attaches later (a deep link: the stepper message comes first). So the session's
   * scene is asked (GET …/scene, tiny while unconnected) until a viewer is there, and the step is sent
   * once more then (cheap: the state is unchanged, no equations come back).
   */
  async watchViewer() {
    const token = (this.viewerToken = (this.viewerToken || 0) + 1);
    const started = performance.now();
    while (!this.destroyed && token === this.viewerToken && performance.now() - started < 60_000) {
      const sid = this.api.session?.session;
      if (sid) {
        try {
          const res = await fetch(`/api/sessions/${encodeURIComponent(sid)}/scene`);
          if (res.ok && (await res.json()).connected) {
            await this.connected;
            if (!this.destroyed && token === this.viewerToken) this.request();
            return;
          }
        } catch {
          /* offline for a moment: try again */
        }
      }
      await new Promise((r) => setTimeout(r, 400));
    }
  }

  /** Resolves when the lab socket is open; on every later re-open the state is sent again. */
  watchConnection() {
    const conn = document.querySelector("#conn");
    const isOpen = () => !conn || conn.dataset.state === "open";
    let wasOpen = isOpen();
    let resolve;
    this.connected = new Promise((r) => (resolve = r));
    if (wasOpen) resolve();
    if (!conn) return;
    const obs = new MutationObserver(() => {
      const open = isOpen();
      if (open && !wasOpen) {
        resolve();
        // the socket re-sends only its last message: if that was ours, the live state would be
        // missing in a new session; setState({}) sends the state, and onState() the stepper again
        if (this.eqs) {
          this.awaiting = null;
          this.api.setState({});
          this.watchViewer(); // a new session gets a new viewer
        }
      }
      wasOpen = open;
      this.renderStatus();
    });
    obs.observe(conn, { attributes: true, attributeFilter: ["data-state"] });
    this.cleanups.push(() => obs.disconnect());
  }

  destroy({ leave }) {
    if (this.destroyed) return;
    this.destroyed = true;
    this.pause();
    for (const f of this.cleanups) f();
    this.cleanups = [];
    if (leave) this.api.send({ type: "stepper", ...this.api.stateFields(), step: null });
    if (window.__robodynStepper) window.__robodynStepper = { ...window.__robodynStepper, active: false };
  }

  // ---- messages ------------------------------------------------------------------------------------
  request({ full = false } = {}) {
    if (this.destroyed) return;
    const fields = this.api.stateFields();
    const msg = { type: "stepper", ...fields, step: this.step };
    if (full) msg.full = true;
    const seq = this.api.send(msg);
    this.sent.set(seq, fields);
    if (this.sent.size > 64) this.sent.delete(this.sent.keys().next().value);
    this.lastSent = seq;
    this.awaiting = { seq, at: performance.now() };
    this.stateDirty = false;
  }

  onState() {
    // slider input: latest value wins, at most one stepper message with a new state in flight
    if (this.awaiting && performance.now() - this.awaiting.at < 2000) {
      this.stateDirty = true;
      return;
    }
    this.request();
  }

  onReply(msg) {
    if (this.destroyed || !this.sent.has(msg.seq) || msg.seq < this.lastReply) return;
    this.lastReply = msg.seq;
    if (this.awaiting && msg.seq >= this.awaiting.seq) this.awaiting = null;
    this.error = null;
    this.colours = msg.colours || this.colours;
    this.summary = msg.summary;
    if (msg.equations) {
      const structureChanged = !this.eqs || this.eqs.length !== msg.equations.length;
      this.eqs = msg.equations;
      this.steps = this.eqs.map((e, k) => ({ e, k })).filter((s) => s.e.pass);
      this.eqSeq = msg.seq;
      this.eqState = this.sent.get(msg.seq);
      this.example = msg.lecture_example || null;
      if (structureChanged) this.buildNav();
      this.resolveWanted();
    } else if (!this.eqs || this.eqs.length !== msg.count) {
      this.request({ full: true }); // the server thinks we have the list; we do not
      return;
    }
    if (this.stateDirty) this.request();
    this.render();
  }

  onError(msg) {
    if (this.destroyed || !this.sent.has(msg.seq)) return;
    if (this.awaiting && msg.seq >= this.awaiting.seq) this.awaiting = null;
    this.lastReply = Math.max(this.lastReply, msg.seq);
    this.error = msg.detail || "error";
    if (this.stateDirty) this.request();
    this.render();
  }

  /** The deep link's step, now that the list is known (the guess may have been wrong). */
  resolveWanted() {
    if (this.wanted) {
      const hit = this.steps.find((s) => stepKey(s.e) === stepKey(this.wanted));
      this.wanted = null;
      if (hit && hit.k !== this.step) {
        this.step = hit.k;
        this.request();
      }
    }
    if (!this.steps.some((s) => s.k === this.step)) {
      this.step = this.steps.length ? this.steps[0].k : 0;
      this.request();
    }
    this.writeUrl();
  }

  // ---- navigation -----------------------------------------------------------------------------------
  pos() {
    return this.steps.findIndex((s) => s.k === this.step);
  }

  goPos(p) {
    if (!this.steps.length) return;
    p = Math.max(0, Math.min(this.steps.length - 1, p));
    const k = this.steps[p].k;
    if (k === this.step) return;
    this.step = k;
    this.request();
    this.render();
    this.writeUrl();
  }

  next() {
    this.goPos(this.pos() + 1);
  }

  prev() {
    this.goPos(this.pos() - 1);
  }

  togglePlay() {
    if (this.playing) this.pause();
    else this.play();
  }

  play() {
    if (!this.steps.length) return;
    if (this.pos() >= this.steps.length - 1) this.goPos(0);
    this.playing = true;
    this.schedule();
    this.renderPlay();
  }

  schedule() {
    clearTimeout(this.timer);
    const seconds = (SPEEDS.find(([s]) => s === this.speed) || SPEEDS[1])[1];
    this.timer = setTimeout(() => {
      if (!this.playing || this.destroyed) return;
      this.next();
      if (this.pos() >= this.steps.length - 1) this.pause();
      else this.schedule();
    }, seconds * 1000);
  }

  pause() {
    this.playing = false;
    clearTimeout(this.timer);
    this.renderPlay();
  }

  onKey(ev) {
    if (this.destroyed || this.panel.hidden || ev.altKey || ev.ctrlKey || ev.metaKey || isTyping(ev.target)) return;
    if (ev.key === "ArrowRight") {
      ev.preventDefault();
      this.next();
    } else if (ev.key === "ArrowLeft") {
      ev.preventDefault();
      this.prev();
    }
  }

  writeUrl() {
    const s = this.steps.find((x) => x.k === this.step);
    if (!s || this.destroyed) return;
    const params = new URLSearchParams(location.search);
    params.set("mode", "ne");
    params.set("step", stepKey(s.e));
    const query = params.toString().replace(/%2C/gi, ",");
    history.replaceState(history.state, "", `${location.pathname}?${query}${location.hash}`);
  }

  applyPreset() {
    const st = this.api.state;
    const partial = { ...LECTURE_PRESET, q: [...LECTURE_PRESET.q], qd: [...LECTURE_PRESET.qd], qdd: [...LECTURE_PRESET.qdd] };
    if (!st.gravity_on) {
      partial.gravity_on = true;
      const box = document.querySelector("#gravity-on");
      if (box) box.checked = true;
    }
    // ¹v̇_1: the slide's result next to the numbers
    const hit = this.steps.find((s) => stepKey(s.e) === "forward.vd.1");
    if (hit) {
      this.step = hit.k;
      this.writeUrl();
    }
    this.awaiting = null; // the preset's state goes out now, with the step
    this.api.setState(partial);
  }

  async exportAs(fmt) {
    const t = this.api.t;
    const f = this.api.stateFields();
    const body = { q: f.q, qd: f.qd, qdd: f.qdd, tool_load: f.tool_load };
    if (!f.gravity_on) body.gravity = [0, 0, 0];
    if (!f.friction_on) body.friction = new Array(this.n).fill(0);
    const id = this.api.robot.id;
    try {
      const res = await fetch(`/api/robots/${encodeURIComponent(id)}/rnea/export?format=${fmt}`, {
        method: "POST",
        headers: { "Content-Type": "application/json" },
        body: JSON.stringify(body),
      });
      if (!res.ok) {
        let detail = `HTTP ${res.status}`;
        try {
          const j = await res.json();
          detail = typeof j.detail === "string" ? j.detail : JSON.stringify(j.detail);
        } catch {
          /* keep the status */
        }
        throw new Error(detail);
      }
      const blob = await res.blob();
      const disp = res.headers.get("content-disposition") || "";
      const ext = { csv: "csv", json: "json", latex: "tex" }[fmt];
      const file = /filename="?([^";]+)"?/.exec(disp)?.[1] || `${id}-newton-euler.${ext}`;
      const url = URL.createObjectURL(blob);
      const a = el("a", { href: url, download: file });
      a.hidden = true;
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10_000);
      this.api.toast(t("ne.exported", { file }));
    } catch (exc) {
      this.api.toast(t("ne.export_failed", { detail: exc.message || String(exc) }));
    }
  }

  // ---- DOM -------------------------------------------------------------------------------------------
  build() {
    const act = (name, cls = "btn") => {
      const b = el("button", { type: "button", class: cls, "data-ne-action": name });
      b.addEventListener("click", () => this.action(name));
      return b;
    };
    this.ui = {};
    const u = this.ui;
    u.start = act("start", "btn ne-btn");
    u.prev = act("prev", "btn ne-btn");
    u.next = act("next", "btn primary ne-btn ne-next");
    u.play = act("play", "btn ne-btn ne-play");
    u.speed = el("select", { class: "ne-speed-select", "data-ne-speed": true });
    for (const [s] of SPEEDS) u.speed.append(el("option", { value: s, text: `${s}×` }));
    u.speed.value = this.speed;
    u.speed.addEventListener("change", () => {
      this.speed = u.speed.value;
      if (this.playing) this.schedule();
    });
    u.speedLabel = el("label", { class: "ne-speed" }, el("span"), u.speed);
    u.jump = el("select", { class: "ne-jump", "data-ne-jump": true });
    u.jump.addEventListener("change", () => {
      const p = this.steps.findIndex((s) => String(s.k) === u.jump.value);
      if (p >= 0) this.goPos(p);
    });
    u.progress = el("span", { class: "ne-progress", "data-ne-progress": true });
    u.preset = act("preset", "chip ne-preset");
    u.exports = EXPORTS.map(([fmt, label]) => {
      const b = el("button", { type: "button", class: "chip ne-export-btn", "data-ne-export": fmt, text: label });
      b.addEventListener("click", () => this.exportAs(fmt));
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
    const root = el(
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
    this.panel.classList.add("ne-panel");
    this.panel.replaceChildren(root);
    u.root = root;
  }

  action(name) {
    if (name === "start") this.goPos(0);
    else if (name === "prev") this.prev();
    else if (name === "next") this.next();
    else if (name === "play") this.togglePlay();
    else if (name === "live") this.api.setMode("live");
    else if (name === "preset") this.applyPreset();
  }

  /** The step list (select with optgroups) and the track of segments, grouped by pass and link. */
  buildNav() {
    const t = this.api.t;
    const u = this.ui;
    const groups = [];
    for (const s of this.steps) {
      const g = `${s.e.pass}.${s.e.index}`;
      if (!groups.length || groups.at(-1).id !== g) groups.push({ id: g, pass: s.e.pass, index: s.e.index, steps: [] });
      groups.at(-1).steps.push(s);
    }
    u.jump.replaceChildren(
      ...groups.map((g) =>
        el(
          "optgroup",
          { label: t(`ne.optgroup.${g.pass}`, { i: g.index }) },
          ...g.steps.map((s) => el("option", { value: String(s.k), text: `${plainSymbol(s.e)} — ${this.qname(s.e)}` })),
        ),
      ),
    );
    const passes = ["forward", "backward"].map((pass) => {
      const mine = groups.filter((g) => g.pass === pass);
      if (!mine.length) return null;
      return el(
        "div",
        { class: `ne-track-pass ne-track-${pass}`, style: `flex-grow:${mine.reduce((a, g) => a + g.steps.length, 0)}` },
        el("div", { class: "ne-track-title", text: t(`ne.pass.${pass}`) }),
        el(
          "div",
          { class: "ne-track-groups" },
          ...mine.map((g) =>
            el(
              "div",
              { class: "ne-track-group", style: `flex-grow:${g.steps.length}` },
              el("div", { class: "ne-track-label", text: t(`ne.group.${g.pass}`, { i: g.index }) }),
              el(
                "div",
                { class: "ne-segs" },
                ...g.steps.map((s) => {
                  const b = el("button", {
                    type: "button",
                    class: "ne-seg",
                    "data-step": String(s.k),
                    title: `${plainSymbol(s.e)} — ${this.qname(s.e)}`,
                    "aria-label": `${plainSymbol(s.e)} — ${this.qname(s.e)}`,
                  });
                  b.style.setProperty("--c", this.colours[s.e.quantity] || "#667");
                  b.addEventListener("click", () => this.goPos(this.steps.indexOf(s)));
                  return b;
                }),
              ),
            ),
          ),
        ),
      );
    });
    u.track.replaceChildren(...passes.filter(Boolean));
  }

  qname(e) {
    const t = this.api.t;
    const params = { next: e.index + 1, sub: sub(e.index + 1) };
    if (e.quantity === "tau") return t(e.joint === "prismatic" ? "ne.q.tau_prismatic" : "ne.q.tau", params);
    return t(`ne.q.${e.quantity}`, params);
  }

  /** Texts that depend on the language only. */
  relabel() {
    const t = this.api.t;
    const u = this.ui;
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
    this.renderPlay();
    if (this.steps.length) this.buildNav();
    this.render();
  }

  renderPlay() {
    const u = this.ui;
    if (!u) return;
    const t = this.api.t;
    u.play.replaceChildren(
      icon(this.playing ? "pause" : "play"),
      el("span", { class: "ne-btn-text", text: t(this.playing ? "ne.pause" : "ne.play") }),
    );
    u.play.setAttribute("aria-label", t(this.playing ? "ne.pause" : "ne.play"));
    u.play.setAttribute("aria-pressed", String(this.playing));
    u.play.title = t(this.playing ? "ne.pause" : "ne.play");
  }

  renderStatus() {
    const u = this.ui;
    const conn = document.querySelector("#conn");
    const open = !conn || conn.dataset.state === "open";
    let text = null;
    if (!this.eqs) text = this.api.t(open ? "ne.loading" : "ne.waiting");
    u.status.hidden = text == null;
    if (text != null) u.status.textContent = text;
    u.errorLine.hidden = !this.error;
    if (this.error) u.errorLine.textContent = this.api.t("ne.error", { detail: this.error });
    u.root.classList.toggle("stale", Boolean(this.error));
  }

  render() {
    if (this.destroyed) return;
    this.renderStatus();
    const u = this.ui;
    const s = this.steps.find((x) => x.k === this.step);
    u.root.classList.toggle("empty", !s);
    if (!s) return;
    const t = this.api.t;
    const lang = getLang();
    const e = s.e;
    const p = this.steps.indexOf(s);
    // an answer that only confirms the step shown (same list, same step) changes nothing on screen
    const signature = `${this.eqSeq}|${s.k}|${lang}|${this.error}`;
    if (signature === this.rendered) {
      this.publish(s, p);
      return;
    }
    this.rendered = signature;
    const count = this.steps.length;
    const colour = this.colours[e.quantity] || "#222";
    u.root.style.setProperty("--q", colour);
    u.root.dataset.pass = e.pass;

    // navigation state
    u.start.disabled = p === 0;
    u.prev.disabled = p === 0;
    u.next.disabled = p === count - 1;
    u.jump.value = String(s.k);
    u.progress.textContent = t("ne.progress", { k: p + 1, n: count });
    for (const seg of u.track.querySelectorAll(".ne-seg")) {
      const k = Number(seg.dataset.step);
      const q = this.steps.findIndex((x) => x.k === k);
      seg.classList.toggle("done", q < p);
      seg.classList.toggle("current", q === p);
      seg.setAttribute("aria-current", q === p ? "step" : "false");
    }

    // header
    u.passLabel.textContent = t(`ne.pass.${e.pass}_long`);
    u.where.textContent = t(`ne.where.${e.pass}`, { i: e.index, next: e.index + 1 });
    u.qname.textContent = this.qname(e);

    // equations

    // result
    this.renderResult(e, colour);

    // side boxes
    this.renderExample(e);
    this.renderInputs(e);
    if (e.simplification) {
      u.simp.replaceChildren(
        el("h4", { text: t("ne.simplification") }),
        el("p", { text: e.simplification[lang] || e.simplification.en }),
        texEl("div", e.simplification.latex, { display: true, cls: "ne-simp-tex" }),
      );
    }
    u.simp.hidden = !e.simplification;
    if (e.slide_note) {
      u.note.replaceChildren(el("h4", { text: t("ne.slide_note") }), el("p", { text: e.slide_note[lang] || e.slide_note.en }));
    }
    u.note.hidden = !e.slide_note;

    // the end: τ from the recursion next to pinocchio's
    const last = p === count - 1;
    const wasHidden = u.summary.hidden;
    u.summary.hidden = !last;
    if (last) this.renderSummary();

    this.fitEquations();
    if (last && wasHidden && !u.summary.hidden) {
      // the climax: τ next to pinocchio's; scroll the panel (only) so that it is in view
      const box = this.panel.getBoundingClientRect();
      const r = u.summary.getBoundingClientRect();
      if (r.bottom > box.bottom) this.panel.scrollTop += Math.min(r.bottom - box.bottom + 8, r.top - box.top - 60);
    }
    this.publish(s, p);
  }

  /** The test hook (LAB_PROTOCOL.md style): what is shown and for which state. */
  publish(s, p) {
    const e = s.e;
    const value = e.result.value;
    window.__robodynStepper = {
      active: true,
      step: s.k,
      position: p,
      id: e.id,
      key: stepKey(e),
      pass: e.pass,
      index: e.index,
      quantity: e.quantity,
      result: Array.isArray(value) ? value.slice() : [value],
      count: this.eqs.length,
      steps: this.steps.length,
      colours: { ...this.colours },
      seq: this.eqSeq,
      state: this.eqState,
      synced: this.lastReply >= this.lastSent && !this.stateDirty,
      error: this.error,
      lang: getLang(),
    };
  }

  renderResult(e, colour) {
    const t = this.api.t;
    const u = this.ui;
    const r = e.result;
    const values = Array.isArray(r.value) ? r.value : [r.value];
    const cells = values.map((v, c) =>
      el("span", {
        class: "ne-cell",
        "data-value": String(v),
        "data-component": String(c),
        title: String(v),
        text: fmt4(v),
      }),
    );
    const vector = Array.isArray(r.value);
    u.result.replaceChildren(
      el("span", { class: "ne-result-label", text: t("ne.result") }),
      texEl("span", r.symbol, { cls: "ne-result-sym" }),
      el("span", { class: "ne-eqsign", text: "=" }),
      vector
        ? el("span", { class: "ne-vec" }, el("span", { class: "ne-paren", text: "(" }), ...cells, el("span", { class: "ne-paren", text: ")" }), el("sup", { class: "ne-T", text: "T" }))
        : el("span", { class: "ne-vec ne-scalar" }, ...cells),
      el("span", { class: "ne-unit", text: r.unit || "" }),
      ...(r.frame == null ? [] : [el("span", { class: "ne-frame", text: t("ne.in_frame", { i: r.frame }) })]),
    );
    u.result.style.setProperty("--q", colour);
  }

  renderInputs(e) {
    const t = this.api.t;
    const rows = e.inputs.map((inp) => {
      const v = inp.value;
      const isMatrix = Array.isArray(v) && Array.isArray(v[0]);
      const source = Array.isArray(v) && !isMatrix ? texRow(v) : texValue(v);
      return el(
        "tr",
        {},
        el("th", { scope: "row" }, texEl("span", inp.symbol)),
        el("td", { class: "ne-in-value", "data-value": JSON.stringify(v) }, texEl("span", source)),
        el("td", { class: "ne-in-unit", text: inp.unit || "–" }),
        el("td", { class: "ne-in-frame", text: inp.frame == null ? "–" : `{${inp.frame}}` }),
      );
    });
    this.ui.inputs.replaceChildren(
      el("h4", { text: t("ne.inputs") }),
      el(
        "table",
        { class: "ne-in-table" },
        el(
          "thead",
          {},
          el(
            "tr",
            {},
            ...["symbol", "value", "unit", "frame"].map((c) => el("th", { scope: "col", text: t(`ne.col.${c}`) })),
          ),
        ),
        el("tbody", {}, ...rows),
      ),
    );
  }

  renderExample(e) {
    const u = this.ui;
    const ex = this.example;
    u.example.hidden = !ex;
    if (!ex) return;
    const t = this.api.t;
    const here = e.pass === "forward" && e.index === 1;
    const row = (key, quantity) => {
      const item = ex[key];
      if (!item) return null;
      const mine = e.quantity === quantity;
      let check = null;
      if (mine) {
        const res = e.result.value;
        const ok = item.value.every((v, c) => Math.abs(v - res[c]) <= 1e-9 * Math.max(1, Math.abs(res[c])));
        check = el("span", { class: `ne-check ${ok ? "ok" : "bad"}`, text: `${ok ? "✓" : "✗"} ${t(ok ? "ne.example.match" : "ne.example.mismatch")}` });
      }
      return el(
        "div",
        { class: `ne-ex-row${mine ? " here" : ""}`, "data-ne-example-row": key },
        texEl("div", item.latex, { cls: "ne-ex-tex" }),
        el(
          "div",
          { class: "ne-ex-num" },
          el("span", { text: `${t("ne.example.here")}:` }),
          texEl("span", `= ${texRow(item.value)}`),
          check,
        ),
      );
    };
    u.example.replaceChildren(
      el("div", { class: "ne-ex-head" }, el("h4", { text: t("ne.example.title") }), u.preset),
      ...(here
        ? [
            el("div", { class: "ne-label", text: t("ne.example.slide") }),
            row("vd_1", "vd"),
            row("vd_c1", "vd_c"),
            el("p", { class: "ne-ex-explain", text: t("ne.example.explain") }),
          ].filter(Boolean)
        : []),
    );
    u.example.classList.toggle("compact", !here);
    u.example.title = here ? "" : t("ne.example.elsewhere");
  }

  renderSummary() {
    const t = this.api.t;
    const sm = this.summary;
    const u = this.ui;
    if (!sm) {
      u.summary.hidden = true;
      return;
    }
    const joints = this.api.robot.joints || [];
    const cell = (v, text, cls) => el("td", { class: `num ${cls}`, "data-value": String(v), title: String(v), text });
    const rows = sm.tau_recursion.map((v, i) =>
      el(
        "tr",
        { "data-joint": String(i) },
        el("th", { scope: "row", text: `${i + 1}` }, el("span", { class: "jtype", text: joints[i]?.type === "prismatic" ? "P" : "R" })),
        cell(v, fmt4(v), "ne-tau-rec"),
        cell(sm.tau_pinocchio[i], fmt4(sm.tau_pinocchio[i]), "ne-tau-pin"),
        cell(sm.difference[i], sci(sm.difference[i]), "ne-tau-diff"),
        el("td", { class: "unit", text: joints[i]?.type === "prismatic" ? "N" : "N·m" }),
      ),
    );
    const ok = sm.max_abs_difference <= SUMMARY_TOL;
    const armature = this.eqs.find((e) => e.id === "armature");
    u.summary.replaceChildren(
      el("h4", { text: t("ne.summary.title") }),
      el(
        "table",
        { class: "ne-sum-table" },
        el(
          "thead",
          {},
          el(
            "tr",
            {},
            ...["joint", "recursion", "pinocchio", "difference", "unit"].map((c) => el("th", { scope: "col", text: t(`ne.summary.${c}`) })),
          ),
        ),
        el("tbody", {}, ...rows),
      ),
      el(
        "p",
        { class: `ne-sum-verdict ${ok ? "ok" : "bad"}`, "data-max": String(sm.max_abs_difference) },
        `${ok ? "✓" : "✗"} ${t(ok ? "ne.summary.ok" : "ne.summary.bad", { max: sci(sm.max_abs_difference) })}`,
      ),
      el("p", { class: "hint", text: t("ne.summary.friction") }),
      ...(armature ? [el("p", { class: "hint", text: armature.note?.[getLang()] || armature.note?.en })] : []),
    );
  }

  /**
   * Fit the equations to the panel's width: shrink a display equation down to 80 %; the numbers
   * equation, if still too wide (3×3 matrices, prismatic joints), is set inline so that KaTeX may
   * break it after a top-level "+" or "=" instead of shrinking it below what a lecture hall can read.
   */
  fitEquations() {
    const e = this.eqs?.[this.step];
    if (!e) return;
    const shrink = (node, min) => {
      let size = 1;
      node.style.fontSize = "1em";
      while (node.scrollWidth > node.clientWidth + 1 && size > min) {
        size *= 0.94;
        node.style.fontSize = `${size.toFixed(3)}em`;
      }
      return node.scrollWidth <= node.clientWidth + 1;
    };
    const u = this.ui;
    for (const [node, source, min] of [
      [u.eq, e.latex, 0.75],
      [u.eqNum, e.latex_numbers, 0.8],
    ]) {
      node.classList.remove("wrap");
      tex(node, source, { display: true });
      if (node.clientWidth && !shrink(node, min)) {
        node.classList.add("wrap");
        node.style.fontSize = `${min + 0.1}em`;
        tex(node, source, { display: false });
      }
    }
  }
}
