// The lab's modes (static/README.md, "Lab modes: the contract"): the api a mode gets (labApi), loading
// a mode's module (static/js/modes/<mode>.js) on first use, switching between modes, and routing the
// server's messages, state changes and connection changes to the mode that subscribed.
//
// The lab's live numbers are the mode "live" (built into lab.js, no module). Every other mode has a
// tab `#mode-tabs [data-mode]` and a panel `[data-mode-panel]` in lab.html.

import { t } from "../i18n.js";

const $ = (sel) => document.querySelector(sel);

/**
 * The modes of one lab page. `host` is what the lab gives them:
 * {robot(), state(), session(), notation, connection(), sendMode(msg) → seq, stateFields(),
 *  showJoints(q, qd), setState(partial), toast(text), url (js/url.js LabUrl), writeUrl(), link(), onLive()}.
 */
export function createModes(host) {
  const handlers = new Map(); // message type → [callback]
  const stateListeners = new Set();
  const connListeners = new Set();
  const modules = new Map();
  let current = "live";

  const subscribe = (set, cb) => {
    set.add(cb);
    return () => set.delete(cb);
  };

  /** Everything a mode may use of the lab (the members are documented in static/README.md). */
  const api = {
    get robot() {
      return host.robot();
    },
    get state() {
      return host.state();
    },
    get session() {
      return host.session();
    },
    get notation() {
      return host.notation;
    },
    get mode() {
      return current;
    },
    /** Send a mode message (its seq is taken from the page's counter). Returns the seq. */
    send: (msg) => host.sendMode(msg),
    /** The current state as the fields of a `state` message (q, qd, qdd, gravity_on, …). */
    stateFields: () => host.stateFields(),
    on(type, cb) {
      if (!handlers.has(type)) handlers.set(type, []);
      handlers.get(type).push(cb);
      return () => handlers.set(type, handlers.get(type).filter((f) => f !== cb));
    },
    onStateChange: (cb) => subscribe(stateListeners, cb),
    /** Show joint values from a mode (e.g. the simulation moving the robot) without sending a state. */
    showJoints: (q, qd) => host.showJoints(q, qd),
    /** Change the state (e.g. a mode's preset): sliders and switches follow and the new state is sent. */
    setState: (partial) => host.setState(partial),
    setMode: (m) => setMode(m),
    t,
    toast: (text) => host.toast(text),
    /** The lab websocket's status: connecting | open | reconnecting | lost. */
    get connection() {
      return host.connection();
    },
    onConnection: (cb) => subscribe(connListeners, cb),
    /** A URL key of the current mode (js/url.js MODE_KEYS), or null. */
    urlKey: (name) => host.url.key(name),
    /** Set URL keys of the current mode (null removes one); the URL is written at once. */
    setUrlKeys(values) {
      host.url.setKeys(values);
      host.writeUrl();
    },
    /** The lab's current URL (path and query). */
    link: () => host.link(),
  };

  function known() {
    return ["live", ...[...document.querySelectorAll("[data-mode-panel]")].map((e) => e.dataset.modePanel)];
  }

  async function setMode(mode) {
    if (!known().includes(mode)) mode = "live";
    if (current !== "live" && current !== mode) {
      try {
        modules.get(current)?.deactivate?.();
      } catch (exc) {
        console.error(exc);
      }
    }
    current = mode;
    for (const b of document.querySelectorAll("#mode-tabs [data-mode]")) {
      b.setAttribute("aria-selected", String(b.dataset.mode === mode));
    }
    for (const p of document.querySelectorAll("[data-mode-panel]")) p.hidden = p.dataset.modePanel !== mode;
    $("#numbers").hidden = mode !== "live";
    host.url.setMode(mode);
    host.writeUrl();
    if (mode === "live") {
      host.onLive();
      return;
    }
    const panel = document.querySelector(`[data-mode-panel="${mode}"]`);
    try {
      if (!modules.has(mode)) {
        panel.textContent = t("lab.mode.loading");
        modules.set(mode, await import(`/static/js/modes/${mode}.js`));
        panel.textContent = "";
      }
      await modules.get(mode).activate(api, panel);
    } catch (exc) {
      console.error(exc);
      panel.textContent = t("lab.mode.failed", { detail: String(exc.message || exc) });
    }
  }

  function bindTabs() {
    for (const b of document.querySelectorAll("#mode-tabs [data-mode]")) {
      b.addEventListener("click", () => setMode(b.dataset.mode));
    }
  }

  return {
    api,
    setMode,
    bindTabs,
    get current() {
      return current;
    },
    /** A server message for the modes (stepper, sim, sim_frame, errors of a mode's seq). */
    dispatch(msg) {
      for (const cb of handlers.get(msg.type) || []) cb(msg);
    },
    stateChanged(state) {
      for (const cb of stateListeners) cb(state);
    },
    connectionChanged(status) {
      for (const cb of connListeners) cb(status);
    },
  };
}
