// The robot's parameters, for redoing an example by hand: a "DH" button beside the robot's name opens
// its standard-DH table (a_i, α_i, d_i, θ offset; DH robots only) and per link the mass m_i, ⁱu_Ci and
// ᶜⁱI — the numbers GET /api/robots/{id} sends as `dh` and `links` (SI: m, rad shown in °, kg, kg·m²).
// Test hooks: #robot-params (button), #robot-params-pop, td[data-param][data-link].

import { t } from "../i18n.js";
import { fmt } from "../format.js";
import { bindPopover } from "../modes/shared/dom.js";

const DEG = 180 / Math.PI;
const vec = (v) => `(${v.map((x) => fmt(x, 4)).join("; ")})`;

function cell(text, param, link) {
  const td = document.createElement("td");
  td.textContent = text;
  if (param) td.dataset.param = param;
  if (link !== undefined) td.dataset.link = String(link);
  return td;
}

function table(head, rows) {
  const tbl = document.createElement("table");
  tbl.className = "params-table";
  const tr = document.createElement("tr");
  for (const h of head) {
    const th = document.createElement("th");
    th.textContent = h;
    tr.append(th);
  }
  tbl.append(tr, ...rows);
  return tbl;
}

export class LabParams {
  constructor(robot) {
    this.robot = robot;
    const title = document.getElementById("robot-meta")?.parentElement;
    if (!title || !Array.isArray(robot.links)) return;
    const wrap = document.createElement("span");
    wrap.className = "robot-info-wrap";
    wrap.innerHTML =
      `<button type="button" id="robot-params" class="robot-info" aria-expanded="false" aria-controls="robot-params-pop">` +
      `<span class="rp-label"></span></button>` +
      `<div id="robot-params-pop" class="robot-info-pop params-pop" role="dialog" hidden></div>`;
    title.append(wrap);
    this.button = wrap.querySelector("button");
    this.pop = wrap.querySelector("#robot-params-pop");
    this.toggle = bindPopover(wrap, this.button, this.pop);
    this.relabel();
  }

  relabel() {
    if (!this.pop) return;
    const r = this.robot;
    this.button.querySelector(".rp-label").textContent = r.dh ? t("lab.params.dh_button") : t("lab.params.button");
    this.button.title = t("lab.params.title");
    const parts = [];
    const h = (key) => {
      const p = document.createElement("p");
      p.className = "ri-head";
      p.textContent = t(key);
      return p;
    };
    if (Array.isArray(r.dh)) {
      parts.push(h("lab.params.dh_head"));
      const rows = r.dh.map((row, i) => {
        const tr = document.createElement("tr");
        tr.append(
          cell(String(i + 1)),
          cell(row.joint === "prismatic" ? "P" : "R"),
          cell(fmt(row.a, 4), "a", i),
          cell(fmt(row.alpha * DEG, 2), "alpha", i),
          cell(row.joint === "prismatic" ? `d${i + 1}` : fmt(row.d, 4), "d", i),
          cell(row.joint === "prismatic" ? fmt(row.theta * DEG, 2) : `θ${i + 1} + ${fmt(row.theta * DEG, 2)}`, "theta", i),
        );
        return tr;
      });
      parts.push(table(["i", "", "a_i [m]", "α_i [°]", "d_i [m]", "θ_i [°]"], rows));
    }
    parts.push(h("lab.params.links_head"));
    const rows = r.links.map((lk, i) => {
      const tr = document.createElement("tr");
      tr.append(
        cell(String(i + 1)),
        cell(fmt(lk.mass, 4), "mass", i),
        cell(vec(lk.u_c), "u_c", i),
        cell(lk.inertia.map((row) => vec(row)).join("\n"), "inertia", i), // one tensor row per line
      );
      return tr;
    });
    parts.push(table(["i", "m_i [kg]", "ⁱu_Ci [m]", "ᶜⁱI [kg·m²]"], rows));
    const note = document.createElement("p");
    note.className = "params-note";
    note.textContent = t(r.frames === "dh" ? "lab.params.note_dh" : "lab.params.note_urdf");
    parts.push(note);
    this.pop.replaceChildren(...parts);
  }
}
