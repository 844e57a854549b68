// Pure helpers of the Newton–Euler stepper: step keys (deep link), plain-text symbols, number formats.

const MINUS = "\u2212";
const SUP = "⁰¹²³⁴⁵⁶⁷⁸⁹";
const SUB = "₀₁₂₃₄₅₆₇₈₉";
export const sup = (n) => String(n).replace(/\d/g, (d) => SUP[d]).replace("-", "⁻");
export const sub = (n) => String(n).replace(/\d/g, (d) => SUB[d]);

/** The lecture's order of the quantities per link (forward) and per frame (backward). */
export const FORWARD = ["omega", "omegad", "vd", "vd_c", "f_c", "n_c"];
export const BACKWARD = ["f", "n", "tau"];

/** "forward.vd.1": the deep-link key of an equation record (pass.quantity.index). */
export const stepKey = (e) => `${e.pass}.${e.quantity}.${e.index}`;

/** {pass, quantity, index} from a deep-link key, or null when it is not one. */
export function parseKey(text) {
  const m = /^(forward|backward)\.([a-z_]+)\.(\d+)$/.exec(String(text || "").trim());
  if (!m) return null;
  const [, pass, quantity, index] = m;
  if (!(pass === "forward" ? FORWARD : BACKWARD).includes(quantity)) return null;
  return { pass, quantity, index: Number(index) };
}

/**
 * Where a key should be in the server's list for a robot with n joints (before the list is known):
 * forward i = 1 … n, six each; backward i = n-1 … 0, three each. null if the key is out of range.
 */
export function guessIndex(key, n) {
  if (!key) return null;
  if (key.pass === "forward") {
    if (key.index < 1 || key.index > n) return null;
    return (key.index - 1) * 6 + FORWARD.indexOf(key.quantity);
  }
  if (key.index < 0 || key.index > n - 1) return null;
  return 6 * n + (n - 1 - key.index) * 3 + BACKWARD.indexOf(key.quantity);
}

/** A plain-text symbol for lists and titles, e.g. ¹v̇C₁, ²f₂, τ₃. */
export function plainSymbol(e) {
  const i = e.index;
  const names = {
    omega: "ω", omegad: "ω̇", vd: "v̇", vd_c: "v̇", f_c: "f", n_c: "n", f: "f", n: "n",
  };
  if (e.quantity === "tau") return `τ${sub(i + 1)}`;
  const c = e.quantity.endsWith("_c") ? `C${sub(i)}` : sub(i);
  return `${sup(i)}${names[e.quantity]}${c}`;
}

/** A number with 4 significant digits, a real minus sign and no "−0". */
export function fmt4(x) {
  if (!Number.isFinite(x)) return String(x);
  if (Math.abs(x) < 5e-13) return "0";
  let s = Math.abs(x) >= 1e5 || Math.abs(x) < 1e-3 ? sci(x, 3) : String(Number(x.toPrecision(4)));
  if (s === "-0") s = "0";
  return s.replace("-", MINUS);
}

/** Scientific notation for display: −7.11 × 10⁻¹⁵ (exact zero stays "0"). */
export function sci(x, digits = 2) {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return "0";
  const [m, e] = x.toExponential(digits).split("e");
  return `${m.replace("-", MINUS)} × 10${sup(Number(e))}`;
}

/** A value (number, vector, matrix) as KaTeX source with 4 significant digits. */
export function texValue(v) {
  const n = (x) => fmt4(x).replace(MINUS, "-").replace(/ × 10(.*)$/, (_, p) => `\\cdot 10^{${unsup(p)}}`);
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
