// The lab websocket (WS /api/sessions/{sid}/ws): JSON text frames, reconnect with backoff.
//
// Only the newest message of each type matters (state, stepper; sim commands are not replayed):
// while the socket is not open, `send()` keeps the latest of each type and sends them on
// (re)connect. After a reconnect the last message of each type is sent again, so the server's
// session shows what the page shows. If the socket fails `giveUpAfter` times in a row
// without ever opening (the session is gone, e.g. the server restarted), `onLost()` is called and
// the page opens a new session (`replace(url)`).

export class LabSocket {
  constructor(url, { onMessage, onStatus, onLost, giveUpAfter = 2 } = {}) {
    this.url = url;
    this.onMessage = onMessage || (() => {});
    this.onStatus = onStatus || (() => {});
    this.onLost = onLost || (() => {});
    this.giveUpAfter = giveUpAfter;
    this.ws = null;
    this.pending = new Map(); // type → newest message not sent yet
    this.last = new Map(); // type → newest message sent
    this.failures = 0; // consecutive connection attempts that never opened
    this.delay = 250;
    this.timer = null;
    this.closed = false;
  }

  static absolute(path) {
    const u = new URL(path, location.href);
    u.protocol = u.protocol === "https:" ? "wss:" : "ws:";
    return u.href;
  }

  connect() {
    clearTimeout(this.timer);
    if (this.closed) return;
    this.onStatus("connecting");
    let opened = false;
    const ws = new WebSocket(LabSocket.absolute(this.url));
    this.ws = ws;
    ws.onopen = () => {
      opened = true;
      this.failures = 0;
      this.delay = 250;
      this.onStatus("open");
      // the state first, then the modes' messages (a stepper step refers to the state)
      const replay = new Map([...this.last, ...this.pending]);
      this.pending = new Map();
      replay.delete("sim"); // a simulation command is not repeated; the mode reconfigures itself
      for (const type of ["state", ...[...replay.keys()].filter((k) => k !== "state")]) {
        if (replay.has(type)) this._send(replay.get(type));
      }
    };
    ws.onmessage = (ev) => {
      let msg;
      try {
        msg = JSON.parse(ev.data);
      } catch {
        return;
      }
      this.onMessage(msg);
    };
    ws.onclose = () => {
      if (this.ws !== ws || this.closed) return;
      this.ws = null;
      if (!opened) this.failures += 1;
      if (this.failures >= this.giveUpAfter) {
        this.failures = 0;
        this.onStatus("lost");
        this.onLost();
        return;
      }
      this.onStatus("reconnecting");
      this.timer = setTimeout(() => this.connect(), this.delay);
      this.delay = Math.min(this.delay * 2, 5000);
    };
    ws.onerror = () => {
      /* onclose follows and handles the reconnect */
    };
  }

  /** Point at a new session's websocket and connect (the last message is sent again). */
  replace(url) {
    if (this.ws) {
      const old = this.ws;
      this.ws = null;
      old.close();
    }
    this.url = url;
    this.connect();
  }

  /** Reconnect later (used when opening a new session failed, e.g. the server is still down). */
  retryLater(fn) {
    this.onStatus("reconnecting");
    clearTimeout(this.timer);
    this.timer = setTimeout(fn, this.delay);
    this.delay = Math.min(this.delay * 2, 5000);
  }

  send(msg) {
    if (this.ws && this.ws.readyState === WebSocket.OPEN) this._send(msg);
    else if (msg.type === "sim") this.pending.set(`sim:${msg.seq}`, msg); // commands queue up in order
    else this.pending.set(msg.type, msg);
  }

  _send(msg) {
    this.last.set(msg.type, msg);
    this.ws.send(JSON.stringify(msg));
  }

  close() {
    this.closed = true;
    clearTimeout(this.timer);
    if (this.ws) this.ws.close();
  }
}
