// The numbers panel: a table joints × parts, a bar chart of the parts per joint (inline SVG) and
// the mass matrix as a heat map. Built once per robot; `update()` only touches text, attributes
// and styles, so one render costs well under a millisecond even for 7 joints.
//
// Test hooks (LAB_PROTOCOL.md): every number cell has data-part, data-joint (0-based) and
// data-value (full precision, SI). Mass-matrix cells: data-part="mass_matrix", data-joint = row,
// data-col = column.

import { fmt, localize } from "../format.js";
import { jointSymbol } from "../joints.js";
import { tex } from "../math.js";
import { getLang } from "../i18n.js";
import { LabNotices } from "./notices.js";
import { LabParams } from "./params.js";

export class NumbersPanel {
  /** `notation`: the notation table (js/notation.js): part order, colours, TeX, labels. */
  constructor({ table, bars, heat, heatLegend }, robot, notation) {
    this.els = { table, bars, heat, heatLegend };
    this.robot = robot;
    this.notation = notation;
    this.order = notation.PART_ORDER; // total, inertial, coriolis, gravity, friction, tool
    this.drawn = [];
    this.last = null;
    this.notices = new LabNotices(robot); // the state's warnings, the robot's notes (js/lab/notices.js)
    this.params = new LabParams(robot); // the DH table and link parameters (js/lab/params.js)
    this.buildTable();
    this.buildHeat();
    this.relabel();
    // the chart is drawn in CSS pixels (viewBox = its size), so its text never scales with the card
    this.size = { w: 560, h: 230 };
    if (window.ResizeObserver) {
      new ResizeObserver(() => {
        const w = Math.round(bars.clientWidth);
        const h = Math.round(bars.clientHeight);
        if (w > 0 && h > 0 && (w !== this.size.w || h !== this.size.h)) {
          this.size = { w, h };
          if (this.last) this.updateBars(this.last, this.drawn);
        }
      }).observe(bars);
    }
  }

  color(part) {
    return this.notation.COLOURS[part];
  }

  // ---- table -------------------------------------------------------------------------------------
  buildTable() {
    const { robot } = this;
    const table = this.els.table;
    table.replaceChildren();
    const thead = table.createTHead();
    const hr = thead.insertRow();
    const th0 = document.createElement("th");
    th0.scope = "col";
    th0.className = "col-joint";
    th0.dataset.i18n = "lab.table.joint";
    hr.append(th0);
    this.headCells = {};
    for (const part of this.order) {
      const th = document.createElement("th");
      th.scope = "col";
      th.className = "col-part";
      th.dataset.head = part;
      th.style.setProperty("--part", this.color(part));
      th.innerHTML = `<span class="part-tex"></span><span class="part-name"><span class="swatch"></span><span class="label"></span></span>`;
      hr.append(th);
      this.headCells[part] = th;
    }
    const thu = document.createElement("th");
    thu.scope = "col";
    thu.className = "col-unit";
    thu.dataset.i18n = "lab.table.unit";
    hr.append(thu);

    const tbody = table.createTBody();
    this.cells = {};
    for (const part of this.order) this.cells[part] = [];
    robot.joints.forEach((joint, i) => {
      const tr = tbody.insertRow();
      const th = document.createElement("th");
      th.scope = "row";
      th.className = "col-joint";
      th.innerHTML = `<span class="jnum">${i + 1}</span><span class="jtype" title="${joint.type}">${jointSymbol(joint.type)}</span>`;
      tr.append(th);
      for (const part of this.order) {
        const td = tr.insertCell();
        td.className = `num part-${part}`;
        td.dataset.part = part;
        td.dataset.joint = String(i);
        td.textContent = "–";
        this.cells[part].push(td);
      }
      const tu = tr.insertCell();
      tu.className = "unit";
      tu.textContent = this.notation.unit("tau", joint.type === "prismatic");
    });
  }

  // ---- heat map ----------------------------------------------------------------------------------
  buildHeat() {
    const n = this.robot.dof;
    const heat = this.els.heat;
    heat.replaceChildren();
    heat.style.setProperty("--n", String(n));
    heat.classList.toggle("dense", n >= 6);
    this.heatCells = [];
    const corner = document.createElement("div");
    corner.className = "hm-head hm-corner";
    heat.append(corner);
    for (let j = 0; j < n; j++) {
      const h = document.createElement("div");
      h.className = "hm-head";
      h.textContent = String(j + 1);
      heat.append(h);
    }
    for (let i = 0; i < n; i++) {
      const h = document.createElement("div");
      h.className = "hm-head";
      h.textContent = String(i + 1);
      heat.append(h);
      const row = [];
      for (let j = 0; j < n; j++) {
        const c = document.createElement("div");
        c.className = "hm-cell";
        c.dataset.part = "mass_matrix";
        c.dataset.joint = String(i);
        c.dataset.col = String(j);
        c.textContent = "–";
        heat.append(c);
        row.push(c);
      }
      this.heatCells.push(row);
    }
  }

  relabel() {
    const lang = getLang();
    for (const part of this.order) {
      const th = this.headCells[part];
      const def = this.notation.parts[part];
      th.querySelector(".label").textContent = def.short[lang];
      tex(th.querySelector(".part-tex"), this.notation.partTex(part));
      th.title = `${def.name[lang]}: ${this.notation.partLabel(part, lang)}`;
    }
    this.notices?.relabel();
    this.params?.relabel();
    if (this.last) this.update(this.last, this.drawn);
  }

  // ---- update ------------------------------------------------------------------------------------
  update(msg, drawnParts) {
    this.last = msg;
    this.drawn = drawnParts;
    this.notices.showState(msg.warnings);
    for (const part of this.order) {
      const values = msg[this.notation.MESSAGE_KEY[part]] || [];
      const cells = this.cells[part];
      for (let i = 0; i < cells.length; i++) {
        const v = values[i];
        const td = cells[i];
        td.dataset.value = String(v);
        td.textContent = fmt(v);
      }
      this.headCells[part].classList.toggle("off", !drawnParts.includes(part));
    }
    this.updateHeat(msg.mass_matrix || []);
    this.updateBars(msg, drawnParts);
  }

  updateHeat(M) {
    let maxAbs = 0;
    for (const row of M) for (const v of row) maxAbs = Math.max(maxAbs, Math.abs(v));
    const scale = maxAbs > 0 ? maxAbs : 1;
    // one number of decimals for the whole matrix: about 4 significant digits on its largest entry
    const decimals = Math.min(6, Math.max(0, 3 - Math.floor(Math.log10(scale))));
    for (let i = 0; i < this.heatCells.length; i++) {
      for (let j = 0; j < this.heatCells[i].length; j++) {
        const v = M[i]?.[j];
        const c = this.heatCells[i][j];
        c.dataset.value = String(v);
        c.textContent = fmt(v, decimals);
        const s = v / scale;
        c.style.background = diverging(s);
        c.classList.toggle("dark", Math.abs(s) > 0.55);
      }
    }
    if (this.els.heatLegend) {
      this.els.heatLegend.querySelector(".lo").textContent = fmt(-scale, decimals);
      this.els.heatLegend.querySelector(".hi").textContent = fmt(scale, decimals);
    }
  }

  updateBars(msg, drawnParts) {
    const svg = this.els.bars;
    const parts = this.order.filter((p) => drawnParts.includes(p));
    const n = this.robot.dof;
    const W = this.size.w;
    const H = this.size.h;
    const ml = 46;
    const mr = 8;
    const mt = 10;
    const mb = 30;
    const plotW = W - ml - mr;
    const plotH = H - mt - mb;
    const y0 = mt + plotH / 2;
    let maxAbs = 0;
    for (const p of parts) for (const v of msg[this.notation.MESSAGE_KEY[p]] || []) maxAbs = Math.max(maxAbs, Math.abs(v));
    const scale = niceCeil(maxAbs);
    const y = (v) => y0 - (v / scale) * (plotH / 2);
    const out = [];
    // grid and ticks
    for (const f of [-1, -0.5, 0, 0.5, 1]) {
      const yy = y(f * scale);
      out.push(`<line class="${f === 0 ? "axis" : "grid"}" x1="${ml}" x2="${W - mr}" y1="${yy}" y2="${yy}"/>`);
      out.push(`<text class="tick" x="${ml - 6}" y="${yy + 4}" text-anchor="end">${fmtTick(f * scale)}</text>`);
    }
    const gw = plotW / n;
    const k = Math.max(parts.length, 1);
    const bw = Math.min(22, (gw * 0.82) / k);
    for (let i = 0; i < n; i++) {
      const gx = ml + i * gw + (gw - bw * k) / 2;
      const unit = this.notation.unit("tau", this.robot.joints[i].type === "prismatic");
      if (i > 0) out.push(`<line class="sep" x1="${ml + i * gw}" x2="${ml + i * gw}" y1="${mt}" y2="${mt + plotH}"/>`);
      parts.forEach((p, b) => {
        const v = (msg[this.notation.MESSAGE_KEY[p]] || [])[i] ?? 0;
        const yv = y(v);
        const top = Math.min(yv, y0);
        const h = Math.max(Math.abs(yv - y0), 0.75);
        out.push(
          `<rect class="bar" data-bar="${p}" data-joint="${i}" x="${(gx + b * bw + 0.5).toFixed(2)}" y="${top.toFixed(2)}" ` +
            `width="${Math.max(bw - 1.5, 1).toFixed(2)}" height="${h.toFixed(2)}" fill="${this.color(p)}"><title>${p} ${i + 1}: ${fmt(v)} ${unit}</title></rect>`,
        );
      });
      const j = this.robot.joints[i];
      const jt = gw >= 44 ? `<tspan class="jt"> ${jointSymbol(j.type)}</tspan>` : "";
      out.push(`<text class="jlabel" x="${ml + (i + 0.5) * gw}" y="${H - 10}" text-anchor="middle">${i + 1}${jt}</text>`);
    }
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    svg.innerHTML = out.join("");
  }
}

/** 1, 2, 5 × 10^k at or above v (a stable axis while sliders move). */
export function niceCeil(v) {
  if (!(v > 0)) return 1;
  const e = 10 ** Math.floor(Math.log10(v));
  for (const m of [1, 2, 2.5, 5, 10]) if (v <= m * e * (1 + 1e-12)) return m * e;
  return 10 * e;
}

function fmtTick(v) {
  // ticks are ±scale and ±scale/2 of a 1-2-2.5-5 scale: three significant digits show them exactly
  return v === 0 ? "0" : localize(String(Number(v.toPrecision(3))).replace("-", "\u2212"));
}

// RdBu, 5 stops: −1 blue … 0 near-white … +1 red
const STOPS = [
  [-1, [33, 102, 172]],
  [-0.5, [146, 197, 222]],
  [0, [247, 247, 247]],
  [0.5, [244, 165, 130]],
  [1, [178, 24, 43]],
];

export function diverging(s) {
  if (!Number.isFinite(s)) return "#ddd";
  const x = Math.max(-1, Math.min(1, s));
  for (let k = 1; k < STOPS.length; k++) {
    const [x1, c1] = STOPS[k];
    const [x0, c0] = STOPS[k - 1];
    if (x <= x1) {
      const u = (x - x0) / (x1 - x0);
      const c = c0.map((a, i) => Math.round(a + u * (c1[i] - a)));
      return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
    }
  }
  return "rgb(178, 24, 43)";
}

