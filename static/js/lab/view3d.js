// The 3D pane's own controls (docs/LAB_PROTOCOL.md, "The 3D view"): fit, camera presets (iso, front, side,
// top), the arcs' scale (one per part or one common scale) and a legend of the parts drawn, with each
// part's colour, dash pattern (notation.json) and scale (90° of arc ≙ value). The camera and the scale
// live on the server (GET/POST /api/sessions/{sid}/view); the URL keys cam and scale (js/url.js) carry
// them, so a link reproduces the view: cam=iso|front|side|top or cam=px,py,pz,lx,ly,lz,ux,uy,uz (m).

import { t, getLang } from "../i18n.js";
import { localize } from "../format.js";

const PRESETS = ["iso", "front", "side", "top"];
const SVG = "http://www.w3.org/2000/svg";

/** Parse the cam URL value: a preset name, or {position, look_at, up} from 9 numbers; null if bad. */
export function parseCamera(text) {
  if (!text) return null;
  if (PRESETS.includes(text)) return text;
  const v = text.split(",").map(Number);
  if (v.length !== 9 || !v.every(Number.isFinite)) return null;
  return { position: v.slice(0, 3), look_at: v.slice(3, 6), up: v.slice(6, 9) };
}

/** The cam URL value of a camera reported by the viewer (4 decimals: 0.1 mm). */
export function cameraText(c) {
  return [...c.position, ...c.look_at, ...c.up].map((x) => String(Math.round(x * 1e4) / 1e4)).join(",");
}

/**
 * The pane's controls. `host`: {session() → the session (sid, token), notation, url (LabUrl), writeUrl(),
 * parts() → the parts drawn}. Returns {fit(), setPreset(name), refresh()}.
 */
export function initView3d(host) {
  const wrap = document.querySelector(".viewer-wrap");
  const bar = document.createElement("div");
  bar.className = "view3d-bar";
  bar.setAttribute("role", "toolbar");
  const legend = document.createElement("div");
  legend.className = "view3d-legend";
  legend.setAttribute("aria-live", "off");
  wrap.append(bar, legend);
  let scales = null;
  let scaleMode = host.url.scale === "common" ? "common" : "part";

  const button = (key, onClick, extra = {}) => {
    const b = document.createElement("button");
    b.type = "button";
    b.className = "view3d-btn";
    b.dataset.view3d = extra.name || key;
    b.addEventListener("click", onClick);
    b.i18nKey = key;
    b.i18nTitle = extra.title;
    bar.append(b);
    return b;
  };
  button("view3d.fit", () => send({ camera: "fit" }), { title: "view3d.fit_title", name: "fit" });
  for (const p of PRESETS) button(`view3d.${p}`, () => setPreset(p), { name: p });
  let legendOn = true;
  const legendBtn = button("view3d.legend", () => {
    legendOn = !legendOn;
    relabel();
  }, { name: "legend" });
  const scaleBtn = button("view3d.scale_part", () => setScale(scaleMode === "part" ? "common" : "part"), {
    title: "view3d.scale_title",
    name: "scale",
  });

  function query() {
    const s = host.session();
    return s ? `/api/sessions/${encodeURIComponent(s.session)}/view?token=${encodeURIComponent(s.token || "")}` : null;
  }

  async function send(body) {
    const url = query();
    if (!url) return null;
    try {
      const res = await fetch(url, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
      if (!res.ok) return null;
      const info = await res.json();
      show(info);
      if (body.camera) setTimeout(async () => (lastCam = (await readCamera()) ?? lastCam), 500);
      return info;
    } catch {
      return null; // the view is cosmetic; the numbers go on
    }
  }

  async function refresh() {
    const url = query();
    if (!url) return null;
    try {
      const res = await fetch(url);
      if (!res.ok) return null;
      const info = await res.json();
      show(info);
      return info;
    } catch {
      return null;
    }
  }

  function setPreset(name) {
    host.url.cam = name;
    host.writeUrl();
    send({ camera: name });
  }

  function setScale(mode) {
    scaleMode = mode;
    host.url.scale = mode === "common" ? "common" : null;
    host.writeUrl();
    send({ scale: mode });
  }

  let drawn = null; // the parts whose arcs the viewer shows now (none while the stepper draws its arrows)
  function show(info) {
    scales = info.scales;
    drawn = info.drawn ?? null;
    scaleMode = info.scale;
    const preset = info.preset;
    for (const b of bar.querySelectorAll("[data-view3d]")) {
      if (PRESETS.includes(b.dataset.view3d)) b.setAttribute("aria-pressed", String(b.dataset.view3d === preset));
    }
    relabel();
  }

  function dashSvg(part) {
    const N = host.notation.parts[part];
    const svg = document.createElementNS(SVG, "svg");
    svg.setAttribute("viewBox", "0 0 56 8");
    svg.setAttribute("class", "view3d-dash");
    svg.setAttribute("aria-hidden", "true");
    const line = document.createElementNS(SVG, "line");
    const width = part === "total" ? 4.5 : 3;
    Object.entries({ x1: 1, y1: 4, x2: 55, y2: 4, stroke: N.colour, "stroke-width": width }).forEach(([k, v]) => line.setAttribute(k, v));
    // the sample draws 1.5 line widths per dash unit (the 3D arcs 2.5), so that a whole period fits
    if (N.dash && N.dash.length) line.setAttribute("stroke-dasharray", N.dash.map((x) => x * 1.5 * width).join(" "));
    svg.append(line);
    return svg;
  }

  /** The common scale as a bar: a quarter arc and what it stands for. */
  function scaleBar(value, lang) {
    const row = document.createElement("div");
    row.className = "view3d-row view3d-scalebar";
    const svg = document.createElementNS(SVG, "svg");
    svg.setAttribute("viewBox", "0 0 36 20");
    svg.setAttribute("class", "view3d-dash");
    svg.setAttribute("aria-hidden", "true");
    const arc = document.createElementNS(SVG, "path");
    Object.entries({ d: "M 4 18 A 16 16 0 0 1 20 2", fill: "none", stroke: "#3b4756", "stroke-width": 3 }).forEach(([k, v]) => arc.setAttribute(k, v));
    svg.append(arc);
    const name = document.createElement("span");
    name.textContent = t("view3d.scale_common");
    const sc = document.createElement("span");
    sc.className = "view3d-scale";
    sc.textContent = t("view3d.per_quarter", { value: `${localize(String(value), lang)} N·m` });
    row.append(svg, name, sc);
    return row;
  }

  function relabel() {
    for (const b of bar.querySelectorAll("[data-view3d]")) {
      b.textContent = t(b.dataset.view3d === "scale" ? (scaleMode === "part" ? "view3d.scale_part" : "view3d.scale_common") : b.i18nKey);
      if (b.i18nTitle) b.title = t(b.i18nTitle);
    }
    scaleBtn.setAttribute("aria-pressed", String(scaleMode === "common"));
    const rows = [];
    const lang = getLang();
    for (const part of host.parts().filter((p) => drawn == null || drawn.includes(p))) {
      const N = host.notation.parts[part];
      if (!N) continue;
      const row = document.createElement("div");
      row.className = "view3d-row";
      row.dataset.part = part;
      const name = document.createElement("span");
      name.textContent = N.label?.[lang] ?? part;
      const sc = document.createElement("span");
      sc.className = "view3d-scale";
      const s = scales?.parts?.[part]?.torque;
      if (s && scaleMode === "part") sc.textContent = t("view3d.per_quarter", { value: `${localize(String(s), lang)} N·m` });
      row.append(dashSvg(part), name, sc);
      rows.push(row);
    }
    const common = scales?.parts?.total?.torque;
    if (rows.length && scaleMode === "common" && common) rows.push(scaleBar(common, lang));
    legend.replaceChildren(...rows);
    legend.hidden = rows.length === 0 || !legendOn;
    legendBtn.setAttribute("aria-pressed", String(legendOn));
    legend.dataset.scale = scaleMode;
  }

  // the camera in the URL: a preset, or the view the user turned to (read when the pointer leaves the pane)
  const wanted = parseCamera(host.url.cam);
  const first = {};
  if (wanted) first.camera = wanted;
  if (scaleMode === "common") first.scale = "common";
  if (Object.keys(first).length) send(first);
  let lastCam = null; // the camera last seen (cam text): a different one on leaving the pane was turned by hand
  async function readCamera() {
    const c = (await refresh())?.client;
    return c ? cameraText(c) : null;
  }
  wrap.addEventListener("pointerleave", async () => {
    const text = await readCamera();
    if (text && lastCam && text !== lastCam) {
      host.url.cam = text;
      host.writeUrl();
    }
    if (text) lastCam = text;
  });
  let timer = null;
  let tries = 0;
  async function refreshSoon(delay = 250) {
    clearTimeout(timer);
    timer = setTimeout(async () => {
      const info = await refresh();
      // the viewer may not be connected yet: ask again until it draws (at most ~20 s)
      if (!info?.scales && tries++ < 20) refreshSoon(1000);
    }, delay);
  }
  window.addEventListener("robodyn:render", () => refreshSoon());
  window.addEventListener("robodyn:lang", relabel);
  relabel();
  /** The view of the URL keys cam and scale, after the lab loaded another state (Back, a sequence). */
  function applyUrl() {
    const body = { scale: host.url.scale === "common" ? "common" : "part" };
    const c = parseCamera(host.url.cam);
    body.camera = c || "iso";
    lastCam = null;
    return send(body);
  }
  return { fit: () => send({ camera: "fit" }), setPreset, refresh, applyUrl };
}
