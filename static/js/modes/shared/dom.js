// Small DOM helpers shared by the lab modes, the comparison page and the lessons (numbers: js/format.js).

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
