// The DH form's inertia tensors and friction (start page, "Add your own robot" → DH table).
//
// Each joint's row gets one more cell, "ᶜI, R": a <details> that opens a small editor for the link's
// inertia tensor about its centre of mass, with the axes of frame {i}, in Corke's order
// Ixx Iyy Izz Ixy Iyz Ixz (kg·m²), and the joint's viscous friction R_ii (N·m·s/rad, or N·s/m for a
// prismatic joint). Left empty (or all zero) the link is a point mass without friction, as before.
// The server checks the tensor (symmetric, positive semi-definite, triangle inequality) and says why
// it refuses one.
//
// js/start.js calls bindDhExtras(table) once and withDhExtras(link, i) for each link it reads.
// Test hooks: `input[data-extra="Ixx|Iyy|Izz|Ixy|Iyz|Ixz|friction"]` in each row.

import { t } from "./i18n.js";
import { parseNumber } from "./format.js";
import { ensureCss } from "./modes/shared/dom.js";

export const INERTIA = ["Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"];
const FIELDS = [...INERTIA, "friction"];
const CSS = "/static/css/dh_form.css";


function extraCell() {
  const td = document.createElement("td");
  td.className = "dh-extra";
  const inputs = FIELDS.map(
    (f) =>
      `<label class="dh-extra-field"><span>${f === "friction" ? "R" : f}</span>` +
      `<input type="text" inputmode="decimal" data-extra="${f}" autocomplete="off" placeholder="0"></label>`,
  ).join("");
  td.innerHTML =
    `<details><summary></summary><div class="dh-extra-box">` +
    `<p class="dh-extra-head dh-extra-inertia"></p><div class="dh-extra-grid">${inputs}</div>` +
    `<p class="hint dh-extra-unit"></p></div></details>`;
  td.addEventListener("input", () => summarize(td));
  return td;
}

function values(td) {
  const out = {};
  for (const f of FIELDS) out[f] = td.querySelector(`[data-extra="${f}"]`).value.trim();
  return out;
}

function summarize(td) {
  const v = values(td);
  const inertia = INERTIA.some((f) => v[f] !== "" && parseNumber(v[f]) !== 0);
  const friction = v.friction !== "" && parseNumber(v.friction) !== 0;
  const parts = [inertia ? t("add.dh.extra.inertia_set") : t("add.dh.extra.point_mass")];
  if (friction) parts.push(`R = ${v.friction}`);
  td.querySelector("summary").textContent = parts.join(", ");
  td.querySelector(".dh-extra-inertia").textContent = t("add.dh.extra.inertia");
  td.querySelector(".dh-extra-unit").textContent = t("add.dh.extra.unit");
}

function enhance(tr) {
  if (tr.querySelector("td.dh-extra")) return;
  const last = tr.lastElementChild; // the remove button's cell stays last
  const td = extraCell();
  tr.insertBefore(td, last);
  summarize(td);
}

/** Add the "ᶜI, R" column to the DH table: its head, and a cell in every row present and to come. */
export function bindDhExtras(table) {
  if (!table || table.dataset.extras) return;
  table.dataset.extras = "1";
  ensureCss(CSS);
  const head = table.tHead?.rows[0];
  if (head) {
    const th = document.createElement("th");
    th.scope = "col";
    th.className = "dh-extra-th";
    th.dataset.i18n = "add.dh.extra";
    th.textContent = t("add.dh.extra");
    head.insertBefore(th, head.lastElementChild);
  }
  const body = table.tBodies[0];
  for (const tr of body.rows) enhance(tr);
  new MutationObserver(() => {
    for (const tr of body.rows) enhance(tr);
  }).observe(body, { childList: true });
  window.addEventListener("robodyn:lang", () => {
    for (const td of body.querySelectorAll("td.dh-extra")) summarize(td);
  });
}

/**
 * `link` (one row of the DH definition) with the row's inertia tensor (Corke's 6-vector, kg·m²) and
 * friction R_ii when given; throws an Error with a readable message for a field that is not a number.
 */
export function withDhExtras(link, i) {
  const tr = document.querySelector("#dh-table tbody")?.rows[i];
  const td = tr?.querySelector("td.dh-extra");
  if (!td) return link;
  const raw = values(td);
  const num = {};
  for (const f of FIELDS) {
    const input = td.querySelector(`[data-extra="${f}"]`);
    const v = raw[f] === "" ? 0 : parseNumber(raw[f]);
    input.classList.toggle("invalid", !Number.isFinite(v));
    if (!Number.isFinite(v)) {
      td.querySelector("details").open = true;
      throw new Error(t("add.bad_number", { row: i + 1, col: f === "friction" ? "R" : f, value: raw[f] }));
    }
    num[f] = v;
  }
  const out = { ...link };
  if (INERTIA.some((f) => num[f] !== 0)) out.inertia = INERTIA.map((f) => num[f]);
  if (num.friction !== 0) out.friction = num.friction;
  return out;
}
