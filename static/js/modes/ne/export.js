// Export of the Newton–Euler trace for the lab's current state: POST /api/robots/{id}/rnea/export
// (docs/LAB_PROTOCOL.md) → a file download (CSV, JSON or LaTeX); a toast says what happened.

import { postForFile, saveBlob } from "../shared/dom.js";

export const EXPORTS = [
  ["csv", "CSV"],
  ["json", "JSON"],
  ["latex", "LaTeX"],
];

/** Download the trace in format `fmt` (csv | json | latex) for the lab's state (`api` = labApi). */
export async function exportTrace(api, fmt) {
  const t = api.t;
  const f = api.stateFields();
  const body = { q: f.q, qd: f.qd, qdd: f.qdd, tool_load: f.tool_load };
  if (!f.gravity_on) body.gravity = [0, 0, 0];
  if (!f.friction_on) body.friction = new Array(api.robot.dof).fill(0);
  const id = api.robot.id;
  try {
    const ext = { csv: "csv", json: "json", latex: "tex" }[fmt];
    const { blob, file } = await postForFile(
      `/api/robots/${encodeURIComponent(id)}/rnea/export?format=${fmt}`,
      body,
      `${id}-newton-euler.${ext}`,
    );
    saveBlob(blob, file);
    api.toast(t("ne.exported", { file }));
  } catch (exc) {
    api.toast(t("ne.export_failed", { detail: exc.message || String(exc) }));
  }
}
