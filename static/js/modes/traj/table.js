// The trajectory mode's table of peak torques: per joint the signed τ of largest |τ| over the motion,
// when it occurs, the joint's effort limit, |τ|/limit and the part with the largest peak; a row over
// its limit is marked (class traj-over, a word, not only a colour).
//
// Test hooks: rows [data-peak-joint="<1…n>"] with data-value (τ, N·m or N), data-t (s), data-limit,
// data-over ("true" | "false").

import { t, getLang } from "../../i18n.js";
import { el } from "../shared/dom.js";
import { fmt, sig } from "../../format.js";
import { PARTS } from "./plots.js";

const MINUS = "\u2212";

export function peakTable(robot, notation, peaks) {
  const lang = getLang();
  const head = el(
    "tr",
    {},
    ...["joint", "peak", "time", "limit", "ratio", "dominant"].map((c) => el("th", { scope: "col", text: t(`traj.col.${c}`) })),
    el("th", { scope: "col" }),
  );
  const rows = peaks.map((p) => {
    const unit = robot.joints[p.joint - 1]?.type === "prismatic" ? "N" : "N·m";
    const dominant = PARTS.reduce((a, b) => (p.parts[b] > p.parts[a] ? b : a), PARTS[0]);
    return el(
      "tr",
      { class: p.over ? "traj-over" : "", dataset: { peakJoint: String(p.joint), value: String(p.tau), t: String(p.t), limit: String(p.limit), over: String(p.over) } },
      el("th", { scope: "row", text: String(p.joint) }),
      el("td", { class: "num", text: `${fmt(p.tau, 2).replace("-", MINUS)} ${unit}` }),
      el("td", { class: "num", text: `${fmt(p.t, 3)} s` }),
      el("td", { class: "num", text: `${sig(p.limit, 4)} ${unit}` }),
      el("td", { class: "num", text: p.ratio == null ? "–" : `${fmt(100 * p.ratio, 1)} %` }),
      el("td", {}, el("span", { class: "traj-swatch", style: `--c:${notation.COLOURS[dominant]}` }), notation.partLabel(dominant, lang)),
      el("td", { class: "traj-flag", text: p.over ? `⚠ ${t("traj.over")}` : t("traj.ok") }),
    );
  });
  return el("table", { class: "traj-peaks", dataset: { trajPeaks: "" } }, el("caption", { text: t("traj.peaks") }), el("thead", {}, head), el("tbody", {}, ...rows));
}
