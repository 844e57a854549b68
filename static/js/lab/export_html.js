// The lab's offline export: one self-contained HTML file (meshcat's static viewer, no server, no
// internet) of the current state, of the Newton–Euler walk at it, or of a short simulation run from it
// (POST /api/robots/{id}/export/html?kind=state|walk|sim, app/api/routes_export.py). A small group at
// the end of the side panel: a choice of what to export and a button; the status line says what happened.

import { getLang } from "../i18n.js";
import { postForFile, saveBlob } from "../modes/shared/dom.js";

const TEXT = {
  en: { title: "Offline export", state: "this state", walk: "Newton–Euler walk", sim: "simulation run (2 s)", button: "Export HTML", busy: "exporting …", done: "saved", failed: "export failed" },
  de: { title: "Offline-Export", state: "dieser Zustand", walk: "Newton–Euler-Durchlauf", sim: "Simulation (2 s)", button: "HTML exportieren", busy: "exportiere …", done: "gespeichert", failed: "Export fehlgeschlagen" },
};
const tx = (key) => (TEXT[getLang()] || TEXT.en)[key];

/** The request body for the lab's state (as /dynamics takes it). */
function body(lab) {
  const s = lab.state;
  const b = { q: s.q.slice(), qd: s.qd.slice(), qdd: s.qdd.slice(), tool_load: { force: s.fN.slice(), moment: s.nN.slice() } };
  if (!s.gravity_on) b.gravity = [0, 0, 0];
  if (!s.friction_on) b.friction = s.q.map(() => 0);
  return b;
}

async function exportHtml(lab, kind, status) {
  status.textContent = tx("busy");
  try {
    const { blob, file } = await postForFile(
      `/api/robots/${encodeURIComponent(lab.robot.id)}/export/html?kind=${kind}`,
      body(lab),
      `${lab.robot.id}-${kind}.html`,
    );
    saveBlob(blob, file);
    status.textContent = `${tx("done")}: ${file}`;
  } catch (exc) {
    status.textContent = `${tx("failed")}: ${exc.message || exc}`;
  }
}

/** Add the export group to the side panel (`lab` = lab.js's lab: robot, state). */
export function buildExportHtml(lab) {
  const panel = document.querySelector("aside.panel");
  if (!panel || panel.querySelector("#export-html")) return;
  const group = document.createElement("section");
  group.className = "group";
  group.id = "export-html";
  const h = document.createElement("h2");
  const select = document.createElement("select");
  select.dataset.exportKind = "";
  const button = document.createElement("button");
  button.type = "button";
  button.className = "chip";
  button.dataset.exportHtml = "";
  const status = document.createElement("p");
  status.className = "hint";
  status.dataset.exportStatus = "";
  status.setAttribute("aria-live", "polite");
  const label = () => {
    h.textContent = tx("title");
    button.textContent = tx("button");
    const kind = select.value || "state";
    select.replaceChildren(...["state", "walk", "sim"].map((k) => new Option(tx(k), k, false, k === kind)));
  };
  label();
  window.addEventListener("robodyn:lang", label);
  button.addEventListener("click", () => exportHtml(lab, select.value, status));
  group.append(h, select, " ", button, status);
  panel.append(group);
}
