// Number formatting for tables and fields (SI inside, rounded only for display).
//
// One number format per language everywhere (lab, stepper, simulation, charts, lessons): German prints a
// decimal comma (3,905), English a point (3.905). Every formatter takes `lang`; its default is the page's
// language (`<html lang>`, which js/i18n.js sets and changes with the DE/EN switch).

import { sup } from "./notation.js";

const MINUS = "\u2212";

/** The page's language for numbers: "de" if `<html lang="de">`, else "en". */
export function pageLang() {
  return globalThis.document?.documentElement?.lang === "de" ? "de" : "en";
}

/** The separator between numbers in a list: "; " in German (the comma is the decimal mark), else ", ". */
export function listSep(lang = pageLang()) {
  return lang === "de" ? "; " : ", ";
}

/** A number string written with a point (and ASCII or real minus) in `lang`: the decimal comma for "de". */
export function localize(s, lang = pageLang()) {
  return lang === "de" ? String(s).replace(/(\d)\.(\d)/g, "$1,$2") : String(s);
}

/**
 * Fixed decimals, a real minus sign, no "−0.000"; large or tiny magnitudes in exponent form.
 * `lang` "de" prints a decimal comma (1,250) as the German lessons do; any other value a point.
 */
export function fmt(v, decimals = 3, lang = pageLang()) {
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
  return localize(s, lang);
}

/** A number for TeX: fixed decimals, no "-0.000", "{,}" as the German decimal comma (`lang` "de"). */
export function texNumber(v, decimals = 3, lang = pageLang()) {
  if (!Number.isFinite(v)) return String(v);
  let s = Math.abs(v) < 0.5 * 10 ** -decimals ? (0).toFixed(decimals) : v.toFixed(decimals);
  if (/^-0\.?0*$/.test(s)) s = s.slice(1);
  return lang === "de" ? s.replace(".", "{,}") : s;
}

/** About 3 significant digits (for the mass matrix cells). */
export function fmtSig(v, lang = pageLang()) {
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
  return localize(s.replace("-", MINUS), lang);
}

/** A value for a text field: ASCII minus, trimmed trailing zeros, the decimal comma in German
 * (parseNumber reads both). */
export function fieldValue(v, decimals, lang = pageLang()) {
  if (!Number.isFinite(v)) return "";
  const s = v.toFixed(decimals);
  const trimmed = s.includes(".") ? s.replace(/0+$/, "").replace(/\.$/, "") : s;
  return localize(trimmed === "-0" ? "0" : trimmed, lang);
}

/** Parse what a user typed: accepts a decimal comma (German keyboards). NaN if not a number. */
export function parseNumber(text) {
  const s = String(text).trim().replace(",", ".").replace(MINUS, "-");
  if (s === "" || !/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(s)) return NaN;
  return Number(s);
}

/** A number with 4 significant digits, a real minus sign and no "−0" (the stepper's results). */
export function fmt4(x, lang = pageLang()) {
  if (!Number.isFinite(x)) return String(x);
  if (Math.abs(x) < 5e-13) return "0";
  let s = Math.abs(x) >= 1e5 || Math.abs(x) < 1e-3 ? sci(x, 3, "en") : String(Number(x.toPrecision(4)));
  if (s === "-0") s = "0";
  return localize(s.replace("-", MINUS), lang);
}

/** Scientific notation for display: −7.11 × 10⁻¹⁵ (exact zero stays "0"). */
export function sci(x, digits = 2, lang = pageLang()) {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return "0";
  const [m, e] = x.toExponential(digits).split("e");
  return `${localize(m.replace("-", MINUS), lang)} × 10${sup(Number(e))}`;
}

/** About `digits` significant digits with a real minus sign; tiny or huge magnitudes as sci(). */
export function sig(v, digits = 4, lang = pageLang()) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-3) return sci(v, Math.max(0, digits - 1), lang);
  return localize(String(Number(v.toPrecision(digits))).replace("-", MINUS), lang);
}

/** An integer with narrow no-break spaces between thousands (1 234 567: never split at a line end). */
export function int(v) {
  return String(Math.round(v))
    .replace(/\B(?=(\d{3})+(?!\d))/g, "\u202f")
    .replace("-", MINUS);
}
