// Pure helpers of the Newton–Euler stepper: step keys (deep link), plain-text symbols, values as TeX.
// The quantities, their order per link (forward) and per frame (backward) and their symbols come from the
// notation table (`N` = js/notation.js makeNotation/loadNotation).

import { fmt4, pageLang } from "../../format.js";

const MINUS = "\u2212";
const SUP = "⁰¹²³⁴⁵⁶⁷⁸⁹";

/** "forward.vd.1": the deep-link key of an equation record (pass.quantity.index). */
export const stepKey = (e) => `${e.pass}.${e.quantity}.${e.index}`;

/** {pass, quantity, index} from a deep-link key, or null when it is not one. */
export function parseKey(text, N) {
  const m = /^(forward|backward)\.([a-z_]+)\.(\d+)$/.exec(String(text || "").trim());
  if (!m) return null;
  const [, pass, quantity, index] = m;
  if (!(pass === "forward" ? N.FORWARD : N.BACKWARD).includes(quantity)) return null;
  return { pass, quantity, index: Number(index) };
}

/**
 * Where a key should be in the server's list for a robot with n joints (before the list is known):
 * forward i = 1 … n, one record per forward quantity each; backward i = n-1 … 0, one per backward
 * quantity each. null if the key is out of range.
 */
export function guessIndex(key, n, N) {
  if (!key) return null;
  const perLink = N.FORWARD.length;
  const perFrame = N.BACKWARD.length;
  if (key.pass === "forward") {
    if (key.index < 1 || key.index > n) return null;
    return (key.index - 1) * perLink + N.FORWARD.indexOf(key.quantity);
  }
  if (key.index < 0 || key.index > n - 1) return null;
  return perLink * n + (n - 1 - key.index) * perFrame + N.BACKWARD.indexOf(key.quantity);
}

/** A plain-text symbol for lists and titles, e.g. ¹v̇C₁, ²f₂, τ₃. */
export const plainSymbol = (e, N) => N.symbolPlain(e.quantity, e.index);

/** A value (number, vector, matrix) as KaTeX source with 4 significant digits ("{,}" as the German
 * decimal comma, so KaTeX sets no space after it). */
export function texValue(v, lang = pageLang()) {
  const comma = (s) => (lang === "de" ? s.replace(".", "{,}") : s);
  const n = (x) => comma(fmt4(x, "en").replace(MINUS, "-").replace(/ × 10(.*)$/, (_, p) => `\\cdot 10^{${unsup(p)}}`));
  if (typeof v === "number") return n(v);
  if (Array.isArray(v) && Array.isArray(v[0])) {
    return `\\begin{bmatrix}${v.map((r) => r.map(n).join(" & ")).join("\\\\ ")}\\end{bmatrix}`;
  }
  if (Array.isArray(v)) return `\\begin{pmatrix}${v.map(n).join("\\\\ ")}\\end{pmatrix}`;
  return String(v);
}

/** A vector as a transposed row, (a, b, c)ᵀ, in KaTeX source: one line in tables. */
export function texRow(v) {
  const cells = v.map((x) => texValue(x));
  return `\\begin{pmatrix}${cells.join(" & ")}\\end{pmatrix}^{T}`;
}

function unsup(s) {
  return [...s].map((c) => (c === "⁻" ? "-" : String(SUP.indexOf(c)))).join("");
}
