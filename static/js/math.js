// KaTeX (vendored in static/vendor/katex, loaded as a classic script before the modules).
// Falls back to plain text where KaTeX is missing, so a label is never empty.

export function tex(el, source, { display = false, fallback } = {}) {
  if (window.katex) {
    try {
      window.katex.render(source, el, { displayMode: display, throwOnError: false, output: "html" });
      return el;
    } catch {
      /* fall through to plain text */
    }
  }
  el.textContent = fallback ?? source;
  return el;
}

/** A <span> with `source` rendered. */
export function texSpan(source, opts = {}) {
  const span = document.createElement("span");
  span.className = "tex";
  return tex(span, source, opts);
}
