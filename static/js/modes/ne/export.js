// Export of the Newton–Euler trace for the lab's current state: POST /api/robots/{id}/rnea/export
// (docs/LAB_PROTOCOL.md) → a file download (CSV, JSON or LaTeX); a toast says what happened.

import { el } from "../shared/dom.js";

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
    api.toast(t("ne.exported", { file }));
  } catch (exc) {
    api.toast(t("ne.export_failed", { detail: exc.message || String(exc) }));
  }
}
