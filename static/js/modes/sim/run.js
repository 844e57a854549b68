// The simulation's side of the protocol (docs/LAB_PROTOCOL.md, "Simulation mode"):
//
//   page → server  {type: "sim", action: "configure", q, qd, source: {kind, params}, dt, method, limits, speed,
//                   gravity_on, friction_on, overlays}: a new run (t = 0, energies 0), paused
//                  {type: "sim", action: "update", <any of source, dt, method, speed, gravity_on,
//                   friction_on, overlays>}: new settings for the current run; t, q, q̇ and the
//                   accumulated energies carry on, playing stays as it was
//                  {type: "sim", action: "start" | "pause" | "stop"}, {action: "reset", q, qd}
//   server → page  {type: "sim", seq, playing, t, q, qd, qdd, tau_applied, parts, energies} per
//                   command, {type: "sim_frame", …} ~30 times a second while playing
//
// Frames are only passed on after the reply to the newest command ("gate"): a frame of the old
// settings that was already on its way never lands after the reply that says what changed.
//
// A new session (the server forgot the old one while the socket was away) holds no run: the mode is
// told (`onLost`) and starts a new run.
//
// Test hooks on the panel: data-sim-ready (the first reply arrived), data-sim-pending (the action of
// a command whose reply is awaited).

import { isControl } from "./settings.js";

/** The `source` of a configure or update message for the page's settings. */
export function sourceMessage(s) {
  if (isControl(s.kind)) {
    return { kind: s.kind, params: { q_target: s.targetQ.slice(), kp: s.gains[s.kind].kp, kd: s.gains[s.kind].kd } };
  }
  if (s.kind === "constant") return { kind: "constant", params: { tau: s.tau.slice() } };
  return { kind: s.kind, params: {} };
}

export class SimRun {
  /** `onSample(msg, {reply})` for every accepted reply or frame, `onError(detail)`, `onLost()`. */
  constructor(api, panel, { onSample, onError, onLost }) {
    this.api = api;
    this.panel = panel;
    this.onSample = onSample;
    this.onErrorCb = onError;
    this.configured = false; // the server holds a run of this page
    this.playing = false;
    this.gate = null; // seq of the newest command: frames wait for its reply
    delete panel.dataset.simReady;
    delete panel.dataset.simPending;
    this.unsub = [
      api.on("sim", (m) => this.onReply(m)),
      api.on("sim_frame", (m) => this.onFrame(m)),
      api.on("error", (m) => this.onError(m)),
      api.onConnection((status) => {
        const id = api.session?.session;
        if (status !== "open" || !this.configured || id === this.sessionId) return;
        this.configured = false;
        this.playing = false;
        this.ungate();
        onLost();
      }),
    ];
  }

  destroy() {
    this.api.send({ type: "sim", action: "stop" });
    for (const u of this.unsub) u();
    this.unsub = [];
    this.playing = false;
  }

  command(action, extra = {}) {
    const seq = this.api.send({ type: "sim", action, ...extra });
    this.gate = seq;
    this.panel.dataset.simPending = action;
    return seq;
  }

  ungate() {
    this.gate = null;
    delete this.panel.dataset.simPending;
  }

  /** A new run from (q, qd) with all settings; paused at t = 0. */
  configure(q, qd, settings, overlays) {
    this.playing = false;
    this.command("configure", {
      q: q.slice(),
      qd: qd.slice(),
      source: sourceMessage(settings),
      dt: settings.dt,
      method: settings.method,
      limits: settings.limits,
      speed: settings.speed,
      gravity_on: settings.gravity_on,
      friction_on: settings.friction_on,
      overlays,
    });
    this.configured = true;
    this.sessionId = this.api.session?.session;
  }

  /** New settings for the current run (only the fields given). */
  update(fields) {
    this.command("update", fields);
  }

  start() {
    this.playing = true;
    this.command("start");
  }

  pause() {
    this.playing = false; // frames still on their way are dropped from now on
    this.command("pause");
  }

  /** Back to (q, qd) at t = 0 with the same settings, paused. */
  reset(q, qd) {
    this.playing = false;
    this.command("reset", { q: q.slice(), qd: qd.slice() });
  }

  onReply(msg) {
    if (msg.stopped) return;
    if (msg.seq !== this.gate) return; // an older command's reply: its state is out of date
    this.ungate();
    if (msg.playing === false) this.playing = false;
    this.onSample(msg, { reply: true });
    this.panel.dataset.simReady = "1";
  }

  onFrame(msg) {
    if (this.gate !== null || !this.playing) return;
    this.onSample(msg, { reply: false });
  }

  onError(msg) {
    // errors reach a mode when their seq is null or one of the mode's own commands
    if (msg.seq === this.gate) this.ungate();
    this.playing = false;
    this.configured = false; // Play starts a new run from the state shown
    this.onErrorCb(msg.detail || "error");
  }
}
