// "Pictures for slides": the 3D view as a PNG (GET /api/sessions/{sid}/view.png: the server asks the
// session's viser client to render a frame, app/api/routes_view.py; the viewer is on another origin, so
// the page cannot read its canvas), the bar chart as SVG/PNG, the numbers as CSV, and printing (the
// print stylesheet css/print.css hides the controls). A group in the side panel.
//
// Test hooks: [data-export-view="3d|bars-svg|bars-png|csv|print"], [data-export-view-status].

import { getLang } from "../i18n.js";
import { download, toCsv } from "../modes/shared/plot_export.js";

const TEXT = {
  en: { title: "Pictures and data", view: "3D view (PNG)", barsSvg: "Bars (SVG)", barsPng: "Bars (PNG)", csv: "Numbers (CSV)", print: "Print", busy: "rendering …", done: "saved", failed: "failed" },
  de: { title: "Bilder und Daten", view: "3D-Ansicht (PNG)", barsSvg: "Balken (SVG)", barsPng: "Balken (PNG)", csv: "Zahlen (CSV)", print: "Drucken", busy: "wird gerendert …", done: "gespeichert", failed: "fehlgeschlagen" },
};
const tx = (key) => (TEXT[getLang()] || TEXT.en)[key];

async function saveView(lab, status) {
  const s = lab.session;
  if (!s) return;
  status.textContent = tx("busy");
  const pane = document.querySelector(".viewer-wrap")?.getBoundingClientRect();
  // the pane's own size: viser renders at most the size its browser window has (larger comes back blank)
  const w = Math.round(Math.min(3840, Math.max(64, pane?.width || 1280)));
  const h = Math.round(Math.min(2160, Math.max(64, pane?.height || 720)));
  try {
    const url = `/api/sessions/${encodeURIComponent(s.session)}/view.png?width=${w}&height=${h}&token=${encodeURIComponent(s.token || "")}`;
    let res = await fetch(url);
    // 409: the viewer is still connecting; 504: it did not send a frame in time (a busy machine): retry
    for (let k = 0; k < 3 && (res.status === 409 || res.status === 504); k++) {
      await new Promise((r) => setTimeout(r, 2000));
      res = await fetch(url);
    }
    if (!res.ok) {
      let detail = `HTTP ${res.status}`;
      try {
        detail = (await res.json()).detail || detail;
      } catch {
        /* keep the status */
      }
      throw new Error(detail);
    }
    download(`${lab.robot.id}-3d.png`, await res.blob());
    status.textContent = `${tx("done")}: ${lab.robot.id}-3d.png`;
  } catch (exc) {
    status.textContent = `${tx("failed")}: ${exc.message || exc}`;
  }
}

/** The bar chart (inline SVG #bars) as a standalone SVG text with its computed styles inlined. */
function barsSvg() {
  const src = document.querySelector("#bars");
  const copy = src.cloneNode(true);
  const box = src.getBoundingClientRect();
  copy.setAttribute("xmlns", "http://www.w3.org/2000/svg");
  copy.setAttribute("width", String(Math.round(box.width)));
  copy.setAttribute("height", String(Math.round(box.height)));
  const from = src.querySelectorAll("*");
  copy.querySelectorAll("*").forEach((el, i) => {
    const cs = getComputedStyle(from[i]);
    for (const p of ["fill", "stroke", "stroke-width", "stroke-dasharray", "font-size", "font-weight", "font-family", "opacity"]) {
      el.style.setProperty(p, cs.getPropertyValue(p));
    }
  });
  const bg = document.createElementNS("http://www.w3.org/2000/svg", "rect");
  copy.insertBefore(bg, copy.firstChild);
  bg.setAttribute("width", "100%");
  bg.setAttribute("height", "100%");
  bg.setAttribute("fill", "#fff");
  return new XMLSerializer().serializeToString(copy);
}

async function barsPng() {
  const text = barsSvg();
  const box = document.querySelector("#bars").getBoundingClientRect();
  const img = new Image();
  img.src = URL.createObjectURL(new Blob([text], { type: "image/svg+xml" }));
  await img.decode();
  const c = document.createElement("canvas");
  c.width = Math.round(box.width * 2);
  c.height = Math.round(box.height * 2);
  c.getContext("2d").drawImage(img, 0, 0, c.width, c.height);
  URL.revokeObjectURL(img.src);
  return await new Promise((resolve) => c.toBlob(resolve, "image/png"));
}

/** The table's numbers (data-value: SI, full precision) as CSV: joint, one column per part, unit. */
function numbersCsv(lab) {
  const parts = [...new Set([...document.querySelectorAll("#tau-table td[data-part]")].map((td) => td.dataset.part))];
  const cols = [lab.robot.joints.map((_, i) => i + 1)];
  for (const p of parts) cols.push(lab.robot.joints.map((_, i) => Number(document.querySelector(`#tau-table td[data-part="${p}"][data-joint="${i}"]`)?.dataset.value)));
  return toCsv(["joint", ...parts.map((p) => `${p} [N·m or N]`)], cols);
}

/** Add the group to the side panel (`lab` = lab.js's lab: robot, session). */
export function buildExportView(lab) {
  const panel = document.querySelector("aside.panel");
  if (!panel || panel.querySelector("#export-view")) return;
  const group = document.createElement("section");
  group.className = "group no-print";
  group.id = "export-view";
  const h = document.createElement("h2");
  const row = document.createElement("div");
  row.className = "presets";
  const status = document.createElement("p");
  status.className = "hint";
  status.dataset.exportViewStatus = "";
  status.setAttribute("aria-live", "polite");
  const buttons = {
    "3d": ["view", () => saveView(lab, status)],
    "bars-svg": ["barsSvg", () => download(`${lab.robot.id}-bars.svg`, barsSvg(), "image/svg+xml")],
    "bars-png": ["barsPng", async () => download(`${lab.robot.id}-bars.png`, await barsPng())],
    csv: ["csv", () => download(`${lab.robot.id}-torques.csv`, numbersCsv(lab), "text/csv")],
    print: ["print", () => window.print()],
  };
  const els = Object.entries(buttons).map(([key, [label, fn]]) => {
    const b = document.createElement("button");
    b.type = "button";
    b.className = "chip";
    b.dataset.exportView = key;
    b.dataset.label = label;
    b.addEventListener("click", fn);
    return b;
  });
  const relabel = () => {
    h.textContent = tx("title");
    for (const b of els) b.textContent = tx(b.dataset.label);
  };
  relabel();
  window.addEventListener("robodyn:lang", relabel);
  row.append(...els);
  group.append(h, row, status);
  panel.append(group);
}
