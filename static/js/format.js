// Number formatting for tables and fields (SI inside, rounded only for display).

import { sup } from "./notation.js";

const MINUS = "\u2212";

/**
 * Fixed decimals, a real minus sign, no "−0.000"; large or tiny magnitudes in exponent form.
 * `lang` "de" prints a decimal comma (1,250) as the German lessons do; any other value a point.
 */
export function fmt(v, decimals = 3, lang = "en") {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  let s;
  if (a !== 0 && (a >= 1e6 || a < 10 ** -decimals / 2)) {
    s = a < 10 ** -decimals / 2 ? (0).toFixed(decimals) : v.toExponential(2);
  } else {
    s = v.toFixed(decimals);
  }
  if (/^-0\.?0*$/.test(s)) s = s.slice(1);
  s = s.replace("-", MINUS);
  return lang === "de" ? s.replace(".", ",") : s;
}

/** A number for TeX: fixed decimals, no "-0.000", "{,}" as the German decimal comma (`lang` "de"). */
export function texNumber(v, decimals = 3, lang = "en") {
  if (!Number.isFinite(v)) return String(v);
  let s = Math.abs(v) < 0.5 * 10 ** -decimals ? (0).toFixed(decimals) : v.toFixed(decimals);
  if (/^-0\.?0*$/.test(s)) s = s.slice(1);
  return lang === "de" ? s.replace(".", "{,}") : s;
}

/** About 3 significant digits (for the mass matrix cells). */
export function fmtSig(v) {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  let s;
  if (a === 0 || a < 5e-5) s = "0";
  else if (a >= 1000) s = v.toFixed(0);
  else if (a >= 100) s = v.toFixed(1);
  else if (a >= 10) s = v.toFixed(2);
  else if (a >= 0.01) s = v.toFixed(3);
  else s = v.toExponential(1);
  if (/^-0\.?0*$/.test(s)) s = s.slice(1);
  return s.replace("-", MINUS);
}

/** A value for an <input type=number>: plain ASCII, trimmed trailing zeros. */
export function fieldValue(v, decimals) {
  if (!Number.isFinite(v)) return "";
  const s = v.toFixed(decimals);
  const trimmed = s.includes(".") ? s.replace(/0+$/, "").replace(/\.$/, "") : s;
  return trimmed === "-0" ? "0" : trimmed;
}

/** Parse what a user typed: accepts a decimal comma (German keyboards). NaN if not a number. */
export function parseNumber(text) {
  const s = String(text).trim().replace(",", ".").replace(MINUS, "-");
  if (s === "" || !/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(s)) return NaN;
  return Number(s);
}

/** A number with 4 significant digits, a real minus sign and no "−0" (the stepper's results). */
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

/** About `digits` significant digits with a real minus sign; tiny or huge magnitudes as sci(). */
export function sig(v, digits = 4) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-3) return sci(v, Math.max(0, digits - 1));
  return String(Number(v.toPrecision(digits))).replace("-", MINUS);
}

/** An integer with narrow no-break spaces between thousands (1 234 567: never split at a line end). */
export function int(v) {
  return String(Math.round(v))
    .replace(/\B(?=(\d{3})+(?!\d))/g, "\u202f")
    .replace("-", MINUS);
}
