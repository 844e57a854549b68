// Keys of the Newton–Euler stepper: → next step, ← previous step, while its panel is shown and the user
// is not typing in a field. Returns the function that removes the listener.

function isTyping(target) {
  return target instanceof HTMLElement && (target.isContentEditable || /^(INPUT|SELECT|TEXTAREA)$/.test(target.tagName));
}

export function bindKeys(panel, { next, prev }) {
  const onKey = (ev) => {
    if (panel.hidden || ev.altKey || ev.ctrlKey || ev.metaKey || isTyping(ev.target)) return;
    if (ev.key === "ArrowRight") {
      ev.preventDefault();
      next();
    } else if (ev.key === "ArrowLeft") {
      ev.preventDefault();
      prev();
    }
  };
  document.addEventListener("keydown", onKey);
  return () => document.removeEventListener("keydown", onKey);
}
