// DOM pieces of the Newton–Euler stepper: KaTeX elements and the small inline SVG icons (the system
// fonts of lecture-hall PCs lack ⏮ ⏵ ⏸). Elements themselves: modes/shared/dom.js `el`.

import { tex } from "../../../math.js";
import { el } from "../../shared/dom.js";

export function texEl(tag, source, { display = false, cls = "" } = {}) {
  const node = el(tag, { class: cls });
  tex(node, source, { display });
  return node;
}

const ICONS = {
  start: "M5 4h2.4v16H5zM20 4v16L8.5 12z",
  prev: "M18 4v16L6 12z",
  next: "M6 4v16l12-8z",
  play: "M7 4v16l13-8z",
  pause: "M6 4h4.5v16H6zM13.5 4H18v16h-4.5z",
  live: "M10 5 3 12l7 7v-4.5c5 0 8.5 1.5 11 5.5-1-5.5-4-10-11-11z",
};

export function icon(name) {
  const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
  svg.setAttribute("viewBox", "0 0 24 24");
  svg.setAttribute("class", "ne-icon");
  svg.setAttribute("aria-hidden", "true");
  const path = document.createElementNS("http://www.w3.org/2000/svg", "path");
  path.setAttribute("d", ICONS[name]);
  path.setAttribute("fill", "currentColor");
  svg.append(path);
  return svg;
}
