// Joint types as symbols and small inline SVG icons (R = revolute, P = prismatic), and the lecture's
// symbol of the joint variable (static/notation.json `joint_variable`: θ in both languages, d for a
// prismatic joint; code and API say q, qd, qdd).

import { sub } from "./notation.js";

const DOTS = { q: ["", ""], qd: ["\\dot{", "}"], qdd: ["\\ddot{", "}"] };
const COMBINING = { q: "", qd: "\u0307", qdd: "\u0308" };

/**
 * The joint variable's TeX for kind q|qd|qdd at joint i (0-based) of type `type` (revolute | prismatic):
 * \theta_{1}, \dot{\theta}_{1}, …; d_{3} for a prismatic joint, as the lecture's DH tables write it.
 */
export function jointTex(notation, kind, i, type = "revolute") {
  const [open, close] = DOTS[kind];
  const tex = notation.data.joint_variable.tex;
  return `${open}${tex[type] ?? tex.generic}${close}_{${i + 1}}`;
}

/** The same as plain text: θ₁, θ̇₁, θ̈₁, d₃ (kind q|qd|qdd, joint i 0-based, type revolute | prismatic). */
export function jointPlain(notation, kind, i, type = "revolute") {
  const symbol = notation.data.joint_variable.symbol;
  return `${symbol[type] ?? symbol.revolute}${COMBINING[kind]}${sub(i + 1)}`;
}

export function jointSymbol(type) {
  return type === "prismatic" ? "P" : "R";
}

export function jointString(joints) {
  return joints.map((j) => jointSymbol(j.type)).join("");
}

const ICONS = {
  // a hinge: a round joint with a link leaving it and an arc arrow around the axis
  revolute: `<svg viewBox="0 0 24 24" width="22" height="22" aria-hidden="true" class="jicon jicon-r">
    <path d="M5.2 8.5 A8 8 0 1 0 9 4.6" fill="none" stroke="currentColor" stroke-width="1.7" stroke-linecap="round"/>
    <path d="M9.6 2.2 L9.2 5.2 L12.1 6.1" fill="none" stroke="currentColor" stroke-width="1.7" stroke-linecap="round" stroke-linejoin="round"/>
    <circle cx="12" cy="12.5" r="3.2" fill="currentColor"/>
  </svg>`,
  // a slider: a guide with a block on it and a double arrow along the axis
  prismatic: `<svg viewBox="0 0 24 24" width="22" height="22" aria-hidden="true" class="jicon jicon-p">
    <rect x="2.5" y="13" width="19" height="3" rx="1" fill="none" stroke="currentColor" stroke-width="1.5"/>
    <rect x="8" y="9.5" width="8" height="10" rx="1.5" fill="currentColor"/>
    <path d="M3 5.5 H21 M3 5.5 l2.6 -2.2 M3 5.5 l2.6 2.2 M21 5.5 l-2.6 -2.2 M21 5.5 l-2.6 2.2" fill="none" stroke="currentColor" stroke-width="1.5" stroke-linecap="round"/>
  </svg>`,
};

export function jointIcon(type) {
  return ICONS[type === "prismatic" ? "prismatic" : "revolute"];
}
