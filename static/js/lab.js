// The live lab for one robot (/lab/{robot_id}); contract: docs/LAB_PROTOCOL.md.
//
// Flow: POST /api/sessions → iframe = session.viewer, websocket = session.ws → on every slider
// `input` event a `state` message with a new seq → render the `dynamics` answer unless a newer one
// was rendered already (latest value wins on the client too) → window.__robodyn.lastRender.

import { api, ApiError, findUserRobot, ensureRobot } from "./api.js";
import { initI18n, t, getLang, bindLangButtons, apply as applyI18n, translateDetail } from "./i18n.js";
import { jointString } from "./joints.js";
import { loadNotation } from "./notation.js";
import { defaultState, stateMessage } from "./lab/state.js";
import { fmt } from "./format.js";
import { LabUrl, parseState, WRITE_DELAY_MS } from "./url.js";
import { createModes } from "./lab/modes.js";
import { LabSocket } from "./lab/socket.js";
import { JointControls } from "./lab/controls.js";
import { buildPanel, relabelPanel, syncModelToggles } from "./lab/panel.js";
import { NumbersPanel } from "./lab/numbers.js";
import { initView3d } from "./lab/view3d.js";
import { SequencePanel } from "./lab/sequence-ui.js";
import { Presentation } from "./lab/present.js";

const $ = (sel) => document.querySelector(sel);

const lab = {
  robotId: null,
  robot: null,
  session: null,
  state: null,
  seq: 0,
  newestSeq: -1, // newest seq rendered or reported as an error
  sentAt: new Map(), // seq → performance.now() when sent (for the round-trip display)
  socket: null,
  controls: null,
  numbers: null,
  notation: null, // js/notation.js
  url: new LabUrl(), // every URL key (js/url.js)
  modes: null, // js/lab/modes.js
  serverError: null, // {seq, detail}
  inputErrors: new Map(), // "kind:i" → text
};

// test and bench hooks (LAB_PROTOCOL.md "Hooks for tests"); sentSeq, lastSent, lastError are extras
window.__robodyn = { session: null, lastSeq: null, lastRender: null, sentSeq: null, lastSent: null, lastError: null };

function robotIdFromPath() {
  const m = location.pathname.match(/\/lab\/([^/]+)\/?$/);
  return m ? decodeURIComponent(m[1]) : lab.url.robot;
}

// ---- messages -------------------------------------------------------------------------------------
function showServerError(detail) {
  const el = $("#error-line");
  if (detail) {
    el.textContent = t("error.server", { detail: translateDetail(detail) });
    el.hidden = false;
  } else {
    el.hidden = true;
    el.textContent = "";
  }
  $("#numbers").classList.toggle("stale", Boolean(detail));
  $("#stale-note").hidden = !detail;
}

function showFatal(text) {
  // nothing to show without a session: replace the lab by the message and a way back
  $("#error-line").hidden = true;
  document.querySelector(".robot-title").hidden = true;
  document.querySelector(".crumb").hidden = true;
  $("#fatal-text").textContent = text;
  $("#fatal").hidden = false;
  $("#lab").hidden = true;
  $("#conn").hidden = true;
  $("#copy-link").hidden = true;
  $("#lab").setAttribute("aria-busy", "false");
  lab.socket?.close();
}

function renderInputErrors() {
  const el = $("#input-error");
  const msgs = [...lab.inputErrors.values()];
  el.hidden = msgs.length === 0;
  el.textContent = msgs.join(" ");
}

function setInputError(key, text) {
  if (text == null) lab.inputErrors.delete(key);
  else lab.inputErrors.set(key, text);
  renderInputErrors();
}

function showLinkProblems(problems) {
  const box = $("#link-problems");
  box.querySelector("ul").replaceChildren(
    ...problems.map((p) => {
      const li = document.createElement("li");
      li.textContent = t(p.key, p.params);
      return li;
    }),
  );
  box.hidden = problems.length === 0;
}

function toast(text) {
  const el = $("#toast");
  el.textContent = text;
  el.hidden = false;
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => (el.hidden = true), 2200);
}

function setConn(status) {
  const el = $("#conn");
  el.dataset.state = status;
  const key = {
    connecting: "lab.status.connecting",
    open: "lab.status.open",
    reconnecting: "lab.status.reconnecting",
    lost: "lab.status.new_session",
  }[status];
  el.querySelector(".txt").dataset.i18n = key;
  el.querySelector(".txt").textContent = t(key);
  lab.modes?.connectionChanged(status);
}

// ---- sending and rendering ------------------------------------------------------------------------
function send() {
  if (!lab.socket) return;
  if (lab.controls && lab.controls.invalidFields().length) return; // nothing sensible to send
  lab.seq += 1;
  const msg = stateMessage(lab.state, lab.seq);
  lab.sentAt.set(lab.seq, performance.now());
  if (lab.sentAt.size > 256) lab.sentAt.delete(lab.sentAt.keys().next().value);
  window.__robodyn.sentSeq = lab.seq;
  window.__robodyn.lastSent = msg;
  lab.socket.send(msg);
  scheduleUrl();
  lab.modes?.stateChanged(lab.state);
}

// ---- modes (Newton–Euler stepper, simulation, Lagrange): js/lab/modes.js, contract in static/README.md
function createLabModes() {
  return createModes({
    robot: () => lab.robot,
    state: () => lab.state,
    session: () => lab.session,
    notation: lab.notation,
    connection: () => $("#conn").dataset.state,
    sendMode(msg) {
      lab.seq += 1;
      lab.socket?.send({ ...msg, seq: lab.seq });
      return lab.seq;
    },
    stateFields() {
      const { type, seq, ...fields } = stateMessage(lab.state, 0);
      return fields;
    },
    showJoints(q, qd) {
      lab.state.q = [...q];
      if (qd) lab.state.qd = [...qd];
      lab.controls?.sync();
      scheduleUrl();
    },
    setState(partial) {
      Object.assign(lab.state, partial);
      lab.controls?.sync();
      syncModelToggles();
      send();
    },
    toast,
    url: lab.url,
    writeUrl,
    link: () => {
      writeUrl();
      return location.pathname + location.search;
    },
    onLive: () => send(),
  });
}

function onMessage(msg) {
  if (msg.type !== "dynamics" && (msg.type !== "error" || msg.seq === null || !lab.sentAt.has(msg.seq))) {
    // messages of a mode (stepper, sim, sim_frame, their errors) go to that mode's handlers
    lab.modes.dispatch(msg);
    if (msg.type !== "error" || msg.seq !== null) return;
  }
  if (typeof msg.seq === "number" && msg.seq < lab.newestSeq) return; // an older answer: skip it
  if (msg.type === "dynamics") {
    lab.numbers.update(msg, lab.state.parts);
    if (typeof msg.seq === "number") lab.newestSeq = msg.seq;
    if (lab.serverError && !(lab.serverError.seq > msg.seq)) {
      lab.serverError = null;
      showServerError(null);
    }
    const sent = lab.sentAt.get(msg.seq);
    lab.timing = { server: msg.server_ms, rtt: sent === undefined ? null : performance.now() - sent };
    renderTiming();
    const hook = window.__robodyn;
    hook.lastSeq = msg.seq;
    hook.lastRender = { seq: msg.seq, t: performance.now() };
    window.dispatchEvent(new CustomEvent("robodyn:render", { detail: hook.lastRender }));
  } else if (msg.type === "error") {
    if (typeof msg.seq === "number") lab.newestSeq = msg.seq;
    lab.serverError = { seq: msg.seq, detail: msg.detail };
    window.__robodyn.lastError = { seq: msg.seq, detail: msg.detail, t: performance.now() };
    showServerError(msg.detail || "error");
  }
}

let urlTimer = null;
function scheduleUrl() {
  clearTimeout(urlTimer);
  urlTimer = setTimeout(writeUrl, WRITE_DELAY_MS);
}

/** A change rests this long (ms) before the URL counts as a state of its own for the browser's Back. */
const SETTLE_MS = 1000;
let settleTimer = null;

function writeUrl() {
  clearTimeout(urlTimer);
  if (!lab.state || !lab.url.write(`/lab/${encodeURIComponent(lab.robotId)}`, lab.state, getLang())) return;
  clearTimeout(settleTimer);
  settleTimer = setTimeout(() => lab.url.settle(), SETTLE_MS);
}

/** The URL now is a state to come Back to (a slider released, a mode chosen, a sequence's step). */
function settleUrl() {
  writeUrl();
  clearTimeout(settleTimer);
  lab.url.settle();
}

/**
 * Show the state of a lab link (a history entry, a lecture sequence's entry): in place for this robot
 * (sliders, switches, mode and its keys follow and the state is sent), else the other robot's page
 * is loaded. `push`: the link gets its own history entry (Back returns to the state before).
 */
async function showLink(link, { push = true } = {}) {
  const url = new URL(link, location.origin);
  const id = decodeURIComponent(url.pathname.replace(/^\/lab\//, "").replace(/\/$/, ""));
  if (id !== lab.robotId) {
    if (!push) {
      location.reload(); // a history entry of another robot (its id changed): load it as it is
      return;
    }
    const params = new URLSearchParams(url.search);
    params.set("lang", getLang());
    location.assign(`${url.pathname}?${params}`);
    return;
  }
  if (push) settleUrl();
  const { state, problems } = parseState(url.search, lab.robot, defaultState(lab.robot, lab.notation), lab.notation.PART_ORDER);
  Object.assign(lab.state, state, { label_scale: lab.state.label_scale });
  lab.inputErrors.clear();
  renderInputErrors();
  lab.controls.sync();
  syncModelToggles();
  lab.linkProblems = problems;
  showLinkProblems(problems);
  lab.url.load(url.search);
  lab.view3d?.applyUrl?.(); // the camera and the arcs' scale of the link (js/lab/view3d.js)
  send();
  await lab.modes.setMode(lab.url.mode);
  settleUrl();
}

// ---- sessions -------------------------------------------------------------------------------------
async function openSession(robotId) {
  try {
    return { session: await api("/api/sessions", { method: "POST", body: { robot: robotId } }), robotId };
  } catch (exc) {
    // a robot of this browser that the server forgot (restart): send its definition again
    if (exc instanceof ApiError && exc.status === 404 && findUserRobot(robotId)) {
      const { id } = await ensureRobot(robotId);
      return { session: await api("/api/sessions", { method: "POST", body: { robot: id } }), robotId: id };
    }
    throw exc;
  }
}

function useSession(session, robotId) {
  lab.session = session;
  lab.robotId = robotId;
  window.__robodyn.session = session.session;
  const iframe = $("#viewer");
  if (session.viewer) {
    iframe.src = viewerUrl(session.viewer);
    iframe.addEventListener("load", () => $("#viewer-placeholder").classList.add("gone"), { once: true });
  } else {
    $("#viewer-placeholder").textContent = t("lab.viewer_missing");
  }
}

function viewerUrl(path) {
  // On this machine, load the 3D viewer from the other loopback name (127.0.0.1 <-> localhost): a
  // different site gets its own renderer process, so WebGL drawing never blocks this page's sliders
  // and numbers (software GL took ~400 ms a frame on the same thread, see bench/latency.py).
  const alt = { "127.0.0.1": "localhost", localhost: "127.0.0.1" }[location.hostname];
  if (!alt || lab.url.viewer === "same-origin") return path;
  return `${location.protocol}//${alt}${location.port ? ":" + location.port : ""}${path}`;
}

async function renewSession() {
  // the websocket's session is gone: open a new one for the same robot, keep the page's state
  try {
    const { session, robotId } = await openSession(lab.robotId);
    useSession(session, robotId);
    writeUrl();
    lab.socket.replace(session.ws);
  } catch (exc) {
    if (exc instanceof ApiError && exc.status === 0) lab.socket.retryLater(renewSession);
    else if (exc instanceof ApiError && exc.status >= 500) lab.socket.retryLater(renewSession);
    else showFatal(t("error.session", { detail: exc.message }));
  }
}

function endSession() {
  if (!lab.session) return;
  lab.socket?.close();
  try {
    fetch(`/api/sessions/${encodeURIComponent(lab.session.session)}?token=${encodeURIComponent(lab.session.token)}`, {
      method: "DELETE",
      keepalive: true,
    });
  } catch {
    /* the server ends idle sessions itself */
  }
}

function renderHeader() {
  const r = lab.robot;
  const name = r.names?.[getLang()] ?? r.name; // the robot file's [names]
  $("#robot-name").textContent = name;
  $("#robot-meta").textContent = `${t("start.dof", { n: r.dof })} · ${jointString(r.joints)}`;
  $("#robot-meta").title = t("joint.types_title");
  document.title = `${name} · RoboDyn Lab`;
}

function onLangChange() {
  renderHeader();
  lab.controls.relabel();
  lab.numbers.relabel();
  relabelPanel();
  lab.sequence?.relabel();
  lab.present?.relabel();
  setConn($("#conn").dataset.state);
  if (lab.serverError) showServerError(lab.serverError.detail);
  for (const el of document.querySelectorAll(".num-field.invalid")) el.dispatchEvent(new Event("input"));
  renderTiming();
  showLinkProblems(lab.linkProblems || []);
  writeUrl();
}

function renderTiming() {
  if (!lab.timing) return;
  const { server, rtt } = lab.timing;
  $("#timing").textContent = t("lab.timing", {
    server: Number.isFinite(server) ? fmt(server, 1) : "–",
    rtt: rtt == null ? "–" : rtt.toFixed(0),
  });
}

function bindCopyLink() {
  $("#copy-link").addEventListener("click", async () => {
    writeUrl();
    const url = location.href;
    try {
      await navigator.clipboard.writeText(url);
      toast(t("lab.copied"));
      return;
    } catch {
      /* not a secure context (http on the lecture-hall network) or no permission */
    }
    const dialog = $("#copy-dialog");
    const input = $("#copy-url");
    input.value = url;
    dialog.hidden = false;
    input.focus();
    input.select();
    try {
      if (document.execCommand("copy")) toast(t("lab.copied"));
    } catch {
      /* the user copies from the field */
    }
  });
  $("#copy-dialog [data-close]").addEventListener("click", () => ($("#copy-dialog").hidden = true));
  $("#link-problems button").addEventListener("click", () => ($("#link-problems").hidden = true));
}

// ---- history, lecture sequences, presentation (js/lab/sequence-ui.js, js/lab/present.js) ---------------
function bindSequences() {
  if (lab.url.embed === "1") return; // the lessons' 3D view: no sequences, no presentation, no history
  lab.sequence = new SequencePanel($("#sequence"), {
    link: () => lab.modes.api.link(),
    show: (link) => showLink(link),
    toast,
    copyManually: (url) => {
      $("#copy-url").value = url;
      $("#copy-dialog").hidden = false;
      $("#copy-url").select();
    },
  });
  lab.present = new Presentation({
    sequence: lab.sequence,
    mode: () => lab.modes.current,
    setMode: (mode) => {
      settleUrl();
      lab.modes.setMode(mode);
    },
    setLabelScale: (s) => {
      if ((lab.state.label_scale ?? 1) === s) return;
      lab.state.label_scale = s;
      send();
    },
    fit: () => {
      lab.view3d?.fit?.();
      return Boolean(lab.view3d?.fit);
    },
  });
  $("#present-btn").addEventListener("click", () => lab.present.toggle());
  // Back and Forward: the state of that entry, shown in place
  window.addEventListener("popstate", () => showLink(location.pathname + location.search, { push: false }));
  // a slider released, a tab chosen: that state is one to come Back to
  document.addEventListener("change", (ev) => {
    if (ev.target instanceof HTMLInputElement && ev.target.closest(".panel")) settleUrl();
  });
  $("#mode-tabs").addEventListener("click", () => settleUrl(), { capture: true });
  lab.url.settle(); // the page's first state is written; the user's first change gets its own entry
  if (lab.url.sequence) lab.sequence.openLink(lab.url.sequence);
}

// ---- start ----------------------------------------------------------------------------------------
async function main() {
  const [, notation] = await Promise.all([initI18n(), loadNotation()]);
  lab.notation = notation;
  lab.modes = createLabModes();
  window.robodynLab = lab.modes.api;
  bindLangButtons();
  bindCopyLink();
  const requested = robotIdFromPath();
  if (!requested) {
    showFatal(t("error.unknown_robot", { id: "" }));
    return;
  }
  let opened;
  try {
    opened = await openSession(requested);
  } catch (exc) {
    if (exc instanceof ApiError && exc.status === 404) showFatal(t("error.unknown_robot", { id: requested }));
    else if (exc instanceof ApiError && exc.status === 0) showFatal(t("error.network"));
    else showFatal(t("error.session", { detail: exc.message }));
    return;
  }
  useSession(opened.session, opened.robotId);
  let robot = opened.session.robot;
  if (!robot || !robot.joints || !robot.poses) {
    robot = { ...(robot || {}), ...(await api(`/api/robots/${encodeURIComponent(lab.robotId)}`)) };
  }
  lab.robot = robot;

  const { state, problems } = parseState(location.search, robot, defaultState(robot, notation), notation.PART_ORDER);
  lab.state = state;
  lab.linkProblems = problems;
  showLinkProblems(problems);

  renderHeader();
  lab.numbers = new NumbersPanel(
    { table: $("#tau-table"), bars: $("#bars"), heat: $("#heat"), heatLegend: $("#heat-legend") },
    robot,
    notation,
  );
  lab.controls = new JointControls($("#joints"), robot, lab.state, notation, {
    onChange: () => send(),
    onInvalid: (kind, i, text) => {
      const field = `${t("lab.joint", { i: i + 1 })}, ${t(`lab.kind.${kind}`)}`;
      setInputError(`${kind}:${i}`, text == null ? null : t("error.not_number", { field, value: text }));
    },
  });
  buildPanel({ lab, send, writeUrl, setInputError });
  lab.view3d = initView3d({ session: () => lab.session, notation, url: lab.url, writeUrl, parts: () => lab.state.parts });
  applyI18n();
  window.addEventListener("robodyn:lang", onLangChange);

  lab.socket = new LabSocket(lab.session.ws, { onMessage, onStatus: setConn, onLost: renewSession });
  lab.socket.connect();
  send();
  writeUrl();
  lab.modes.bindTabs();
  if (lab.url.embed === "1") document.body.classList.add("embed");
  lab.modes.setMode(lab.url.mode);
  $("#lab").setAttribute("aria-busy", "false");
  bindSequences();
  window.addEventListener("pagehide", (ev) => {
    if (!ev.persisted) endSession();
  });
}

main().catch((exc) => {
  console.error(exc);
  showFatal(String(exc.message || exc));
});
