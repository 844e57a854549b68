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

/** Link a stylesheet once (a module that brings its own CSS). */
export function ensureCss(href) {
  if (document.querySelector(`link[href="${href}"]`)) return;
  document.head.append(el("link", { rel: "stylesheet", href }));
}

/**
 * POST `body` as JSON to `path` and return the file it answers: {blob, file} (the name from
 * Content-Disposition, else `fallback`). Throws an Error with the server's `detail` on 4xx/5xx.
 */
export async function postForFile(path, body, fallback) {
  const res = await fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body),
  });
  if (!res.ok) {
    let detail = `HTTP ${res.status}`;
    try {
      const j = await res.json();
      detail = typeof j.detail === "string" ? j.detail : JSON.stringify(j.detail);
    } catch {
      /* keep the status */
    }
    throw new Error(detail);
  }
  const disp = res.headers.get("content-disposition") || "";
  return { blob: await res.blob(), file: /filename="?([^";]+)"?/.exec(disp)?.[1] || fallback };
}

/** Let the browser save `blob` as `file` (a hidden link, clicked once). */
export function saveBlob(blob, file) {
  const url = URL.createObjectURL(blob);
  const a = el("a", { href: url, download: file });
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/**
 * A button that opens and closes `pop` (a click outside or Esc closes it); returns toggle(open).
 * Used by the lab's robot info and parameter popovers.
 */
export function bindPopover(wrap, button, pop) {
  const toggle = (open) => {
    pop.hidden = !open;
    button.setAttribute("aria-expanded", String(open));
  };
  button.addEventListener("click", (ev) => {
    ev.stopPropagation();
    toggle(pop.hidden);
  });
  document.addEventListener("click", (ev) => {
    if (!pop.hidden && !wrap.contains(ev.target)) toggle(false);
  });
  document.addEventListener("keydown", (ev) => {
    if (ev.key === "Escape" && !pop.hidden) toggle(false);
  });
  return toggle;
}
