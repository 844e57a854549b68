// The Newton–Euler stepper's controller: the protocol with the server (docs/LAB_PROTOCOL.md,
// "Newton–Euler stepper"), which step is shown, its URL key `step`, and the render of one step from the
// pieces in render/*. Everything of the lab goes through `api` (static/README.md, "Lab modes").
//
// Test hook: window.__robodynStepper = {step, id, key, result, count, seq, state, synced, …} after each
// render.

import { getLang } from "../../i18n.js";
import { guessIndex, parseKey, plainSymbol, stepKey } from "./steps.js";
import { Playback } from "./playback.js";
import { bindKeys } from "./keys.js";
import { exportTrace } from "./export.js";
import { buildLayout, relabelLayout, renderPlay, renderStatus } from "./render/layout.js";
import { buildNav, markNav } from "./render/nav.js";
import { renderInputs, renderResult } from "./render/result.js";
import { renderExample, renderNotes, renderSummary } from "./render/boxes.js";
import { fitEquations } from "./render/equations.js";

/** The preset "the lecture's example" for lecture-2link: s₁ = ½, θ̇₁²a₁ = 1, θ̈₁a₁ = 2. */
const LECTURE_PRESET = { q: [Math.PI / 6, Math.PI / 2], qd: [1, 0], qdd: [2, 0] };
/** How long a stepper message may stay unanswered before a newer state is sent anyway. */
const IN_FLIGHT_MS = 2000;

export class Stepper {
  constructor(api, panel) {
    this.api = api;
    this.N = api.notation;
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
    this.destroyed = false;
    const key = parseKey(api.urlKey("step"), this.N);
    this.wanted = key; // a deep link's step until the list is known
    this.step = guessIndex(key, this.n, this.N) ?? 0;
    this.cleanups = [];
    this.playback = new Playback({
      canPlay: () => this.steps.length > 0,
      atEnd: () => this.pos() >= this.steps.length - 1,
      rewind: () => this.goPos(0),
      advance: () => this.next(),
      onChange: () => this.ui && renderPlay(this.ui, this.playback.playing, api.t),
    });
    this.ui = buildLayout(
      panel,
      {
        action: (name) => this.action(name),
        speed: (value) => this.playback.setSpeed(value),
        jump: (value) => {
          const p = this.steps.findIndex((s) => String(s.k) === value);
          if (p >= 0) this.goPos(p);
        },
        exportAs: (fmt) => exportTrace(api, fmt),
      },
      this.playback.speed,
    );
  }

  async start() {
    this.cleanups.push(
      this.api.on("stepper", (m) => this.onReply(m)),
      this.api.on("error", (m) => this.onError(m)),
      this.api.onStateChange(() => this.onState()),
      bindKeys(this.panel, { next: () => this.next(), prev: () => this.prev() }),
    );
    const onLang = () => this.relabel();
    const onResize = () => fitEquations(this.ui, this.eqs?.[this.step]);
    window.addEventListener("robodyn:lang", onLang);
    window.addEventListener("resize", onResize);
    this.cleanups.push(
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

  /** `connected` resolves when the lab socket is open; on every later re-open the state is sent again. */
  watchConnection() {
    let wasOpen = this.api.connection === "open";
    let resolve;
    this.connected = new Promise((r) => (resolve = r));
    if (wasOpen) resolve();
    this.cleanups.push(
      this.api.onConnection((status) => {
        const open = status === "open";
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
        this.showStatus();
      }),
    );
  }

  destroy({ leave }) {
    if (this.destroyed) return;
    this.destroyed = true;
    this.playback.stop();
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
    if (this.awaiting && performance.now() - this.awaiting.at < IN_FLIGHT_MS) {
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

  action(name) {
    if (name === "start") this.goPos(0);
    else if (name === "prev") this.prev();
    else if (name === "next") this.next();
    else if (name === "play") this.playback.toggle();
    else if (name === "live") this.api.setMode("live");
    else if (name === "preset") this.applyPreset();
  }

  /** The URL key `step` (pass.quantity.index) follows the step shown. */
  writeUrl() {
    const s = this.steps.find((x) => x.k === this.step);
    if (!s || this.destroyed) return;
    this.api.setUrlKeys({ step: stepKey(s.e) });
  }

  applyPreset() {
    const partial = { q: [...LECTURE_PRESET.q], qd: [...LECTURE_PRESET.qd], qdd: [...LECTURE_PRESET.qdd] };
    if (!this.api.state.gravity_on) partial.gravity_on = true; // the lab's switch follows setState
    // ¹v̇_1: the slide's result next to the numbers
    const hit = this.steps.find((s) => stepKey(s.e) === "forward.vd.1");
    if (hit) {
      this.step = hit.k;
      this.writeUrl();
    }
    this.awaiting = null; // the preset's state goes out now, with the step
    this.api.setState(partial);
  }

  // ---- rendering ------------------------------------------------------------------------------------
  /** "¹v̇C₁ — Linear acceleration at the centre of mass": a step in lists and tooltips. */
  title(e) {
    return `${plainSymbol(e, this.N)} — ${this.N.name(e.quantity, getLang(), e.index, e.joint === "prismatic")}`;
  }

  buildNav() {
    buildNav(this.ui, this.steps, {
      t: this.api.t,
      title: (e) => this.title(e),
      colour: (q) => this.colours[q],
      goTo: (s) => this.goPos(this.steps.indexOf(s)),
    });
  }

  relabel() {
    relabelLayout(this.ui, this.api.t);
    renderPlay(this.ui, this.playback.playing, this.api.t);
    if (this.steps.length) this.buildNav();
    this.render();
  }

  showStatus() {
    renderStatus(this.ui, { loaded: Boolean(this.eqs), open: this.api.connection === "open", error: this.error }, this.api.t);
  }

  render() {
    if (this.destroyed) return;
    this.showStatus();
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
    const colour = this.colours[e.quantity] || "#222";
    u.root.style.setProperty("--q", colour);
    u.root.dataset.pass = e.pass;
    markNav(u, this.steps, s, p, t);
    u.passLabel.textContent = t(`ne.pass.${e.pass}_long`);
    u.where.textContent = t(`ne.where.${e.pass}`, { i: e.index, next: e.index + 1 });
    u.qname.textContent = this.N.name(e.quantity, lang, e.index, e.joint === "prismatic");
    renderResult(u, e, colour, t);
    renderExample(u, e, this.example, t);
    renderInputs(u, e, t);
    renderNotes(u, e, t, lang);

    // the end: τ from the recursion next to pinocchio's
    const last = p === this.steps.length - 1;
    const wasHidden = u.summary.hidden;
    u.summary.hidden = !last;
    if (last) renderSummary(u, this.summary, this.eqs, this.api.robot.joints || [], this.N, t, lang);

    fitEquations(u, this.eqs[this.step]);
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
}
