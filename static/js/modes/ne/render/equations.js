// The equation of a step, in the lecture's symbols and with the numbers put in, fitted to the panel.

import { tex } from "../../../math.js";
import { pageLang } from "../../../format.js";

/** The server's numbers equation in the page's number format: "{,}" as the German decimal comma
 * (digits.digits only, not a length such as 0.5em). */
export function localTex(source, lang = pageLang()) {
  return lang === "de" && source ? source.replace(/(\d)\.(\d+)(?![a-zA-Z\d])/g, "$1{,}$2") : source;
}

/**
 * Fit the equations to the panel's width: shrink a display equation down to 80 %; the numbers
 * equation, if still too wide (3×3 matrices, prismatic joints), is set inline so that KaTeX may
 * break it after a top-level "+" or "=" instead of shrinking it below what a lecture hall can read.
 */
export function fitEquations(u, e) {
  if (!e) return;
  const shrink = (node, min) => {
    let size = 1;
    node.style.fontSize = "1em";
    while (node.scrollWidth > node.clientWidth + 1 && size > min) {
      size *= 0.94;
      node.style.fontSize = `${size.toFixed(3)}em`;
    }
    return node.scrollWidth <= node.clientWidth + 1;
  };
  for (const [node, source, min] of [
    [u.eq, e.latex, 0.75],
    [u.eqNum, localTex(e.latex_numbers), 0.8],
  ]) {
    node.classList.remove("wrap");
    tex(node, source, { display: true });
    if (node.clientWidth && !shrink(node, min)) {
      node.classList.add("wrap");
      node.style.fontSize = `${min + 0.1}em`;
      tex(node, source, { display: false });
    }
  }
}
