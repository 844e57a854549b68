// The stepper's side boxes and its closing table: the lecture's worked example (lecture-2link), the
// simplification and slide note of an equation, and at the last step τ from the recursion next to
// pinocchio's.

import { el } from "../../shared/dom.js";
import { texEl } from "./dom.js";
import { fmt4, sci } from "../../../format.js";
import { texRow } from "../steps.js";
import { jointSymbol } from "../../../joints.js";

const SUMMARY_TOL = 1e-9;
const EXAMPLE_TOL = 1e-9;

/** The slide's example (`example` = the server's lecture_example or null) next to step `e`. */
export function renderExample(u, e, example, t) {
  u.example.hidden = !example;
  if (!example) return;
  const here = e.pass === "forward" && e.index === 1;
  const row = (key, quantity) => {
    const item = example[key];
    if (!item) return null;
    const mine = e.quantity === quantity;
    let check = null;
    if (mine) {
      const res = e.result.value;
      const ok = item.value.every((v, c) => Math.abs(v - res[c]) <= EXAMPLE_TOL * Math.max(1, Math.abs(res[c])));
      check = el("span", {
        class: `ne-check ${ok ? "ok" : "bad"}`,
        text: `${ok ? "✓" : "✗"} ${t(ok ? "ne.example.match" : "ne.example.mismatch")}`,
      });
    }
    return el(
      "div",
      { class: `ne-ex-row${mine ? " here" : ""}`, "data-ne-example-row": key },
      texEl("div", item.latex, { cls: "ne-ex-tex" }),
      el("div", { class: "ne-ex-num" }, el("span", { text: `${t("ne.example.here")}:` }), texEl("span", `= ${texRow(item.value)}`), check),
    );
  };
  u.example.replaceChildren(
    el("div", { class: "ne-ex-head" }, el("h4", { text: t("ne.example.title") }), u.preset),
    ...(here
      ? [
          el("div", { class: "ne-label", text: t("ne.example.slide") }),
          row("vd_1", "vd"),
          row("vd_c1", "vd_c"),
          el("p", { class: "ne-ex-explain", text: t("ne.example.explain") }),
        ].filter(Boolean)
      : []),
  );
  u.example.classList.toggle("compact", !here);
  u.example.title = here ? "" : t("ne.example.elsewhere");
}

/** The equation's simplification against the slide and its slide note, if it has them. */
const SUBS = { 0: "₀", 1: "₁", 2: "₂", 3: "₃", 4: "₄", 5: "₅", 6: "₆", 7: "₇", 8: "₈", 9: "₉", "+": "₊", "-": "₋", i: "ᵢ", "(": "₍", ")": "₎" };

/** A note's plain-text indices as subscripts: "ⁱu_{i+1}" → "ⁱuᵢ₊₁" (the server writes TeX-like "_{…}"). */
export function plainIndices(text) {
  return String(text).replace(/_\{([^{}]*)\}|_([0-9i])/g, (m, group, one) => {
    const body = group ?? one;
    return [...body].every((c) => c in SUBS) ? [...body].map((c) => SUBS[c]).join("") : m;
  });
}

export function renderNotes(u, e, t, lang) {
  if (e.simplification) {
    u.simp.replaceChildren(
      el("h4", { text: t("ne.simplification") }),
      el("p", { text: plainIndices(e.simplification[lang] || e.simplification.en) }),
      texEl("div", e.simplification.latex, { display: true, cls: "ne-simp-tex" }),
    );
  }
  u.simp.hidden = !e.simplification;
  if (e.slide_note) {
    u.note.replaceChildren(el("h4", { text: t("ne.slide_note") }), el("p", { text: plainIndices(e.slide_note[lang] || e.slide_note.en) }));
  }
  u.note.hidden = !e.slide_note;
}

/**
 * τ of the recursion next to pinocchio's (`sm` = the server's summary), per joint, with the verdict;
 * `N` the notation table (units).
 */
export function renderSummary(u, sm, eqs, joints, N, t, lang) {
  if (!sm) {
    u.summary.hidden = true;
    return;
  }
  const cell = (v, text, cls) => el("td", { class: `num ${cls}`, "data-value": String(v), title: String(v), text });
  const rows = sm.tau_recursion.map((v, i) =>
    el(
      "tr",
      { "data-joint": String(i) },
      el("th", { scope: "row", text: `${i + 1}` }, el("span", { class: "jtype", text: jointSymbol(joints[i]?.type) })),
      cell(v, fmt4(v), "ne-tau-rec"),
      cell(sm.tau_pinocchio[i], fmt4(sm.tau_pinocchio[i]), "ne-tau-pin"),
      cell(sm.difference[i], sci(sm.difference[i]), "ne-tau-diff"),
      el("td", { class: "unit", text: N.unit("tau", joints[i]?.type === "prismatic") }),
    ),
  );
  const ok = sm.max_abs_difference <= SUMMARY_TOL;
  const armature = eqs.find((e) => e.id === "armature");
  u.summary.replaceChildren(
    el("h4", { text: t("ne.summary.title") }),
    el(
      "table",
      { class: "ne-sum-table" },
      el(
        "thead",
        {},
        el(
          "tr",
          {},
          ...["joint", "recursion", "pinocchio", "difference", "unit"].map((c) => el("th", { scope: "col", text: t(`ne.summary.${c}`) })),
        ),
      ),
      el("tbody", {}, ...rows),
    ),
    el(
      "p",
      { class: `ne-sum-verdict ${ok ? "ok" : "bad"}`, "data-max": String(sm.max_abs_difference) },
      `${ok ? "✓" : "✗"} ${t(ok ? "ne.summary.ok" : "ne.summary.bad", { max: sci(sm.max_abs_difference) })}`,
    ),
    el("p", { class: "hint", text: t("ne.summary.friction") }),
    ...(armature ? [el("p", { class: "hint", text: armature.note?.[lang] || armature.note?.en })] : []),
  );
}
