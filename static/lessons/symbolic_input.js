// A formula field of a symbolic exercise: a text input, a live preview of how the server's parser reads
// the text (POST /api/lessons/symbolic/preview → {latex}, rendered with KaTeX; its 422 detail shown as
// the error), and a help box with the grammar and the allowed names with their spellings.
//
// The server is the one truth: the preview shows exactly what the checker will parse. Requests are
// debounced (150 ms); an answer older than the newest request is dropped (latest wins).
//
// Hooks for tests: input.sym-input[data-field="<key>"][data-i="0"]; .sym-preview[data-field="<key>"]
// with data-state="empty|ok|error|pending"; the rendered TeX in .sym-tex, the error in .sym-error.

import { api } from "/static/js/api.js";
import { tex } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";

const DEBOUNCE_MS = 150;

function helpBox(f, ui) {
  const names = el("ul", { class: "sym-names" });
  for (const s of f.symbols || []) {
    const li = el("li", {});
    li.append(tex(el("span", { class: "sym-name-tex" }), s.tex, { fallback: s.plain }));
    li.append(el("code", { text: s.spellings.join(", ") }));
    names.append(li);
  }
  return el(
    "details",
    { class: "sym-help" },
    el("summary", { text: ui["ex.sym.help_title"] }),
    el("p", { text: f.help || ui["ex.sym.help"] }),
    names,
  );
}

/** The row of one symbolic field (same outer hooks as the numeric rows: .field-row[data-key]);
 * `withHelp`: show the grammar box below it (once per exercise). */
export function symbolicRow(f, ui, lang, withHelp = true) {
  const row = el("div", { class: "field-row sym-row", "data-key": f.key });
  const label = el("span", { class: "field-label" });
  tex(label, `${f.label} =`, { fallback: f.key });
  const input = el("input", {
    type: "text",
    autocomplete: "off",
    autocapitalize: "off",
    spellcheck: "false",
    maxlength: "2000",
    "data-field": f.key,
    "data-i": "0",
    class: "sym-input",
    placeholder: ui["ex.sym.placeholder"],
    "aria-label": f.key,
  });
  const texOut = el("span", { class: "sym-tex" });
  const errOut = el("span", { class: "sym-error", role: "status" });
  const preview = el(
    "div",
    { class: "sym-preview", "data-field": f.key, "data-state": "empty", "aria-live": "polite" },
    el("span", { class: "sym-preview-label hint", text: ui["ex.sym.preview"] }),
    texOut,
    errOut,
  );
  row.append(label, input, el("span", { class: "field-msg", "aria-live": "polite" }), preview);
  if (withHelp) row.append(helpBox(f, ui));

  const names = (f.symbols || []).map((s) => s.name);
  let seq = 0;
  let timer = null;
  const update = async () => {
    const text = input.value;
    const mine = ++seq;
    if (!text.trim()) {
      preview.dataset.state = "empty";
      texOut.textContent = "";
      errOut.textContent = "";
      return;
    }
    preview.dataset.state = "pending";
    try {
      const res = await api("/api/lessons/symbolic/preview", { method: "POST", body: { text, symbols: names, lang } });
      if (mine !== seq) return;
      tex(texOut, res.latex, { display: false, fallback: text });
      errOut.textContent = "";
      preview.dataset.state = "ok";
    } catch (exc) {
      if (mine !== seq) return;
      texOut.textContent = "";
      errOut.textContent = exc.message || ""; // the server's message, shown as text, never as markup
      preview.dataset.state = "error";
    }
  };
  input.addEventListener("input", () => {
    clearTimeout(timer);
    timer = setTimeout(update, DEBOUNCE_MS);
  });
  // a restored answer (after a reload) gets its preview too
  row.refreshPreview = update;
  return row;
}
