// One equation's result (the computed quantity with its unit and frame) and its inputs (symbol, value,
// unit, frame). The cells carry data-value (full precision, SI) for the tests.

import { el } from "../../shared/dom.js";
import { texEl } from "./dom.js";
import { fmt4 } from "../../../format.js";
import { texRow, texValue } from "../steps.js";

export function renderResult(u, e, colour, t) {
  const r = e.result;
  const values = Array.isArray(r.value) ? r.value : [r.value];
  const cells = values.map((v, c) =>
    el("span", {
      class: "ne-cell",
      "data-value": String(v),
      "data-component": String(c),
      title: String(v),
      text: fmt4(v),
    }),
  );
  const vector = Array.isArray(r.value);
  u.result.replaceChildren(
    el("span", { class: "ne-result-label", text: t("ne.result") }),
    texEl("span", r.symbol, { cls: "ne-result-sym" }),
    el("span", { class: "ne-eqsign", text: "=" }),
    vector
      ? el(
          "span",
          { class: "ne-vec" },
          el("span", { class: "ne-paren", text: "(" }),
          ...cells,
          el("span", { class: "ne-paren", text: ")" }),
          el("sup", { class: "ne-T", text: "T" }),
        )
      : el("span", { class: "ne-vec ne-scalar" }, ...cells),
    el("span", { class: "ne-unit", text: r.unit || "" }),
    ...(r.frame == null ? [] : [el("span", { class: "ne-frame", text: t("ne.in_frame", { i: r.frame }) })]),
  );
  u.result.style.setProperty("--q", colour);
}

export function renderInputs(u, e, t) {
  const rows = e.inputs.map((inp) => {
    const v = inp.value;
    const isMatrix = Array.isArray(v) && Array.isArray(v[0]);
    const source = Array.isArray(v) && !isMatrix ? texRow(v) : texValue(v);
    return el(
      "tr",
      {},
      // symbol with unit and frame under it: two columns, so a 3×3 matrix fits the side box at 1366 px
      el("th", { scope: "row" }, texEl("span", inp.symbol),
        el("span", { class: "ne-in-meta" },
          el("span", { class: "ne-in-unit", title: t("ne.col.unit"), text: inp.unit || "–" }),
          el("span", { class: "ne-in-frame", title: t("ne.col.frame"), text: inp.frame == null ? "" : `{${inp.frame}}` }))),
      el("td", { class: "ne-in-value", "data-value": JSON.stringify(v) }, texEl("span", source)),
    );
  });
  u.inputs.replaceChildren(
    el("h4", { text: t("ne.inputs") }),
    el(
      "table",
      { class: "ne-in-table" },
      el(
        "thead",
        {},
        el("tr", {}, ...["symbol", "value"].map((c) => el("th", { scope: "col", text: t(`ne.col.${c}`) }))),
      ),
      el("tbody", {}, ...rows),
    ),
  );
}
