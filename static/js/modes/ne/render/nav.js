// The stepper's navigation: the step list (a select with optgroups per pass and link), the track of
// coloured segments, and which of them are done / current.

import { el } from "../../shared/dom.js";

/**
 * Rebuild the list and the track for `steps` ([{e, k}]). `title(e)` the text of a step ("¹v̇C₁ — …"),
 * `colour(quantity)`, `goTo(s)` when a segment is clicked.
 */
export function buildNav(u, steps, { t, title, colour, goTo }) {
  const groups = [];
  for (const s of steps) {
    const g = `${s.e.pass}.${s.e.index}`;
    if (!groups.length || groups.at(-1).id !== g) groups.push({ id: g, pass: s.e.pass, index: s.e.index, steps: [] });
    groups.at(-1).steps.push(s);
  }
  u.jump.replaceChildren(
    ...groups.map((g) =>
      el(
        "optgroup",
        { label: t(`ne.optgroup.${g.pass}`, { i: g.index }) },
        ...g.steps.map((s) => el("option", { value: String(s.k), text: title(s.e) })),
      ),
    ),
  );
  const passes = ["forward", "backward"].map((pass) => {
    const mine = groups.filter((g) => g.pass === pass);
    if (!mine.length) return null;
    return el(
      "div",
      { class: `ne-track-pass ne-track-${pass}`, style: `flex-grow:${mine.reduce((a, g) => a + g.steps.length, 0)}` },
      el("div", { class: "ne-track-title", text: t(`ne.pass.${pass}`) }),
      el(
        "div",
        { class: "ne-track-groups" },
        ...mine.map((g) =>
          el(
            "div",
            { class: "ne-track-group", style: `flex-grow:${g.steps.length}` },
            el("div", { class: "ne-track-label", text: t(`ne.group.${g.pass}`, { i: g.index }) }),
            el(
              "div",
              { class: "ne-segs" },
              ...g.steps.map((s) => {
                const b = el("button", {
                  type: "button",
                  class: "ne-seg",
                  "data-step": String(s.k),
                  title: title(s.e),
                  "aria-label": title(s.e),
                });
                b.style.setProperty("--c", colour(s.e.quantity) || "#667");
                b.addEventListener("click", () => goTo(s));
                return b;
              }),
            ),
          ),
        ),
      ),
    );
  });
  u.track.replaceChildren(...passes.filter(Boolean));
}

/** Buttons, list, counter and track for step `s` at position `p` of `steps`. */
export function markNav(u, steps, s, p, t) {
  const count = steps.length;
  u.start.disabled = p === 0;
  u.prev.disabled = p === 0;
  u.next.disabled = p === count - 1;
  u.jump.value = String(s.k);
  u.progress.textContent = t("ne.progress", { k: p + 1, n: count });
  for (const seg of u.track.querySelectorAll(".ne-seg")) {
    const k = Number(seg.dataset.step);
    const q = steps.findIndex((x) => x.k === k);
    seg.classList.toggle("done", q < p);
    seg.classList.toggle("current", q === p);
    seg.setAttribute("aria-current", q === p ? "step" : "false");
  }
}
