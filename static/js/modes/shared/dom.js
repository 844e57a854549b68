// Small DOM helpers shared by the lab modes (sim, lagrange) and the comparison page.

/** `el("div", {class: "x", dataset: {k: "v"}, text: "…"}, child, …)`: an element with attributes. */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v == null || v === false) continue;
    if (k === "class") node.className = v;
    else if (k === "text") node.textContent = v;
    else if (k === "html") node.innerHTML = v;
    else if (k === "dataset") Object.assign(node.dataset, v);
    else if (k === "style") node.style.cssText = v;
    else if (k.startsWith("on") && typeof v === "function") node.addEventListener(k.slice(2), v);
    else node.setAttribute(k, v === true ? "" : String(v));
  }
  for (const c of children.flat()) {
    if (c == null || c === false) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return node;
}

/** An element with a translated text that `i18n.apply()` refreshes on a language change. */
export function tr(tag, key, t, attrs = {}) {
  return el(tag, { ...attrs, dataset: { ...(attrs.dataset || {}), i18n: key }, text: t(key) });
}

const CSS_ID = "robodyn-modes-css";

/** Inject static/css/modes.css once (the lab page does not link it itself). */
export function ensureModesCss() {
  if (document.getElementById(CSS_ID) || document.querySelector('link[href$="/static/css/modes.css"]')) return;
  document.head.append(el("link", { id: CSS_ID, rel: "stylesheet", href: "/static/css/modes.css" }));
}

/**
 * Copy text to the clipboard: the async API where allowed (secure context), else a hidden
 * textarea and execCommand("copy") (http on the lecture-hall network). Resolves true on success.
 */
export async function copyText(text) {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    /* not a secure context or no permission */
  }
  const ta = el("textarea", { style: "position:fixed;left:-9999px;top:0;opacity:0", readonly: true });
  ta.value = text;
  document.body.append(ta);
  ta.select();
  let ok = false;
  try {
    ok = document.execCommand("copy");
  } catch {
    ok = false;
  }
  ta.remove();
  return ok;
}

const MINUS = "\u2212";

/** A number with about `digits` significant digits, a real minus sign; exponent form when tiny/huge. */
export function sig(v, digits = 4) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return "0";
  const a = Math.abs(v);
  let s;
  if (a >= 1e6 || a < 1e-3) s = v.toExponential(Math.max(0, digits - 2));
  else s = Number(v.toPrecision(digits)).toString();
  return s.replace("-", MINUS);
}

/** Exponent form "1.2·10⁻⁹" for small differences and drifts (0 stays "0"). */
export function sci(v, digits = 2) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return "0";
  const [m, e] = v.toExponential(digits - 1).split("e");
  const exp = Number(e);
  if (exp >= -2 && exp <= 3) return sig(v, digits + 1);
  const sup = String(exp).replace(/[-0-9]/g, (c) => "⁻⁰¹²³⁴⁵⁶⁷⁸⁹"["-0123456789".indexOf(c)]);
  return `${m.replace("-", MINUS)}·10${sup}`;
}

/** Integer with thin-space thousands separators (1 234 567). */
export function int(v) {
  return Math.round(v)
    .toString()
    .replace(/\B(?=(\d{3})+(?!\d))/g, "\u2009");
}
