// Exercise cards: fields by kind, answers sent to the server for checking, hints and solutions shown
// as the server returns them, progress kept via progress.js.
//
// Hooks for tests: article.exercise[data-exercise][data-state="open|wrong|solved|revealed"];
// inputs [data-field="<key>"][data-i="<k>"]; unit selects [data-unit="<key>"]; choices
// input[data-option="<id>"]; ordering li[data-item="<id>"] with .up/.down buttons; formulas (kind
// "symbolic") in symbolic_input.js (input.sym-input[data-field], .sym-preview).

import { api } from "/static/js/api.js";
import { texSpan } from "/static/js/math.js";
import { el } from "/static/js/modes/shared/dom.js";
import { getRecord, putRecord } from "./progress.js";
import { symbolicRow } from "./symbolic_input.js";

export function typeset(root) {
  if (window.renderMathInElement) {
    window.renderMathInElement(root, {
      delimiters: [
        { left: "\\[", right: "\\]", display: true },
        { left: "\\(", right: "\\)", display: false },
      ],
      throwOnError: false,
    });
  }
}

// --- fields ---------------------------------------------------------------------------------------------

function unitSelect(f, ui) {
  const sel = el("select", { "data-unit": f.key, "aria-label": ui["ex.unit"] });
  for (const u of f.units) sel.append(el("option", { value: u.id, text: u.text || "1" }));
  sel.value = f.unit;
  if (f.units.length === 1 && !f.units[0].id) sel.hidden = true;
  return sel;
}

function numberInput(f, i, size) {
  return el("input", {
    type: "text",
    inputmode: "decimal",
    autocomplete: "off",
    spellcheck: "false",
    "data-field": f.key,
    "data-i": String(i),
    class: `num-input ${size}`,
    "aria-label": `${f.key} ${i + 1}`,
  });
}

function fieldRow(f, ui) {
  const row = el("div", { class: "field-row", "data-key": f.key });
  row.append(el("span", { class: "field-label" }, texSpan(`${f.label} =`)));
  const shape = f.shape;
  if (shape.length === 0) {
    row.append(numberInput(f, 0, "wide"));
  } else {
    const rows = shape[0];
    const cols = shape.length === 2 ? shape[1] : 1;
    const grid = el("div", { class: `entry-grid ${shape.length === 2 ? "matrix" : "vector"}` });
    grid.style.gridTemplateColumns = `repeat(${cols}, auto)`;
    for (let k = 0; k < rows * cols; k++) grid.append(numberInput(f, k, "cell"));
    row.append(grid);
  }
  row.append(unitSelect(f, ui));
  row.append(el("span", { class: "field-msg", "aria-live": "polite" }));
  return row;
}

function choiceList(view, ui) {
  const box = el("fieldset", { class: "choices" });
  box.append(el("legend", { class: "hint", text: view.multiple ? ui["ex.multiple"] : ui["ex.single"] }));
  for (const o of view.options) {
    const input = el("input", {
      type: view.multiple ? "checkbox" : "radio",
      name: `choice-${view.id}`,
      value: o.id,
      "data-option": o.id,
    });
    box.append(el("label", { class: "choice" }, input, el("span", { html: o.html })));
  }
  return box;
}

function orderList(view, ui) {
  const wrap = el("div", { class: "ordering" });
  wrap.append(el("p", { class: "hint", text: ui["ex.order_hint"] }));
  const list = el("ol", { class: "order-list" });
  for (const o of view.options) {
    const up = el("button", { type: "button", class: "icon-btn up", "aria-label": ui["ex.up"], text: "↑" });
    const down = el("button", { type: "button", class: "icon-btn down", "aria-label": ui["ex.down"], text: "↓" });
    const li = el("li", { "data-item": o.id }, el("span", { class: "item-text", html: o.html }), up, down);
    up.addEventListener("click", () => li.previousElementSibling && li.parentNode.insertBefore(li, li.previousElementSibling));
    down.addEventListener("click", () => li.nextElementSibling && li.parentNode.insertBefore(li.nextElementSibling, li));
    list.append(li);
  }
  wrap.append(list);
  return wrap;
}

// --- reading and restoring answers ---------------------------------------------------------------------------

function readAnswer(card, view) {
  if (view.kind === "choice") {
    return { choice: [...card.querySelectorAll("input[data-option]:checked")].map((i) => i.value) };
  }
  if (view.kind === "ordering") {
    return { order: [...card.querySelectorAll("li[data-item]")].map((li) => li.dataset.item) };
  }
  const out = {};
  if (view.kind === "symbolic") {
    for (const f of view.fields) out[f.key] = { value: card.querySelector(`input[data-field="${CSS.escape(f.key)}"]`).value };
    return out;
  }
  for (const f of view.fields) {
    const inputs = [...card.querySelectorAll(`input[data-field="${CSS.escape(f.key)}"]`)];
    const unit = card.querySelector(`select[data-unit="${CSS.escape(f.key)}"]`).value;
    let value;
    if (f.shape.length === 0) value = inputs[0].value;
    else if (f.shape.length === 1) value = inputs.map((i) => i.value);
    else {
      value = [];
      for (let r = 0; r < f.shape[0]; r++) value.push(inputs.slice(r * f.shape[1], (r + 1) * f.shape[1]).map((i) => i.value));
    }
    out[f.key] = { value, unit };
  }
  return out;
}

function restoreAnswer(card, view, answer) {
  if (!answer) return;
  if (view.kind === "choice") {
    for (const i of card.querySelectorAll("input[data-option]")) i.checked = (answer.choice || []).includes(i.value);
    return;
  }
  if (view.kind === "ordering") {
    const list = card.querySelector(".order-list");
    for (const id of answer.order || []) {
      const li = list.querySelector(`li[data-item="${CSS.escape(id)}"]`);
      if (li) list.append(li);
    }
    return;
  }
  for (const f of view.fields) {
    const a = answer[f.key];
    if (!a) continue;
    const flat = [a.value].flat(2);
    card.querySelectorAll(`input[data-field="${CSS.escape(f.key)}"]`).forEach((inp, k) => {
      inp.value = flat[k] ?? "";
    });
    const sel = card.querySelector(`select[data-unit="${CSS.escape(f.key)}"]`);
    if (sel && a.unit && [...sel.options].some((o) => o.value === a.unit)) sel.value = a.unit;
    card.querySelector(`.field-row[data-key="${CSS.escape(f.key)}"]`)?.refreshPreview?.();
  }
}

// --- feedback --------------------------------------------------------------------------------------------------

function showResult(card, view, res, ui) {
  const fb = card.querySelector(".feedback");
  fb.innerHTML = "";
  fb.dataset.status = res.status;
  fb.append(el("span", { html: res.message }));
  for (const row of card.querySelectorAll(".field-row")) {
    const r = res.fields?.[row.dataset.key];
    row.classList.toggle("wrong", Boolean(r && !r.correct));
    row.classList.toggle("right", Boolean(r && r.correct));
    // one field: its message is already the feedback line; several: say which one is off and how
    const msg = r && !r.correct && view.fields.length > 1 ? r.message : "";
    // formula feedback carries TeX (made by the server, no student text): rendered by typeset() below
    if (view.kind === "symbolic") row.querySelector(".field-msg").innerHTML = msg;
    else row.querySelector(".field-msg").textContent = msg;
  }
  const hints = card.querySelector(".hints");
  hints.innerHTML = "";
  (res.hints || []).forEach((h, k) => {
    hints.append(el("li", {}, el("strong", { text: `${ui["ex.hint_n"].replace("{n}", k + 1)}: ` }), el("div", { html: h })));
  });
  hints.hidden = !(res.hints || []).length;
  const sol = card.querySelector(".solution");
  sol.innerHTML = "";
  if (res.solution) {
    sol.append(el("h4", { text: ui["ex.solution"] }));
    sol.append(el("div", { class: "solution-text", html: res.solution }));
    if (res.reference?.length) {
      const ref = el("p", { class: "reference" }, el("strong", { text: `${ui["ex.reference"]}: ` }));
      res.reference.forEach((r, k) => {
        if (k) ref.append(";  ");
        if (r.tex) ref.append(texSpan(`${r.label} = ${r.tex}`));
        else ref.append(el("span", { class: "ref-item", html: r.html }));
      });
      sol.append(ref);
    }
    if (res.stepper) {
      const label = ui["ex.open_stepper"].replace("{step}", `\\(${res.stepper.label}\\)`);
      const a = el("a", { class: "btn stepper-link", href: res.stepper.url, target: "_blank", "data-step": res.stepper.step, html: label });
      const show = el("button", { type: "button", class: "btn ghost", text: ui["ex.show_stepper"] });
      const holder = el("div", { class: "stepper-holder" });
      show.addEventListener("click", () => {
        holder.replaceChildren(el("iframe", { src: `${res.stepper.url}&embed=1`, title: "stepper", loading: "lazy" }));
        show.hidden = true;
      });
      sol.append(el("div", { class: "stepper-row" }, a, show), holder);
    }
    sol.hidden = false;
  } else {
    sol.hidden = true;
  }
  typeset(card);
}

function setState(card, rec, ui) {
  const state = rec?.solved ? "solved" : rec?.revealed ? "revealed" : rec?.wrong ? "wrong" : "open";
  card.dataset.state = state;
  const badge = card.querySelector(".ex-status");
  badge.textContent = state === "solved" ? `✓ ${ui["ex.solved"]}` : state === "revealed" ? ui["ex.revealed"] : "";
  const att = card.querySelector(".attempts");
  att.textContent = rec?.wrong ? ui["ex.attempts"].replace("{n}", rec.wrong + (rec.solved ? 1 : 0)) : "";
}

// --- one card --------------------------------------------------------------------------------------------------

export function renderExercise(view, ctx) {
  const { lesson, lang, ui, progress, onProgress } = ctx;
  const card = el("article", { class: "exercise card", id: `ex-${view.id}`, "data-exercise": view.id, "data-kind": view.kind });
  const head = el(
    "header",
    { class: "ex-title" },
    el("span", { class: "badge", text: ui[`ex.kind.${view.kind}`] }),
    el("h3", { text: view.title }),
    el("span", { class: "ex-status" }),
  );
  const form = el("form", { class: "answer", novalidate: true });
  if (view.kind === "choice") form.append(choiceList(view, ui));
  else if (view.kind === "ordering") form.append(orderList(view, ui));
  else if (view.kind === "symbolic") view.fields.forEach((f, k) => form.append(symbolicRow(f, ui, lang, k === 0)));
  else for (const f of view.fields) form.append(fieldRow(f, ui));
  const checkBtn = el("button", { type: "submit", class: "btn primary check", text: ui["ex.check"] });
  const giveUp = el("button", { type: "button", class: "btn ghost give-up", text: ui["ex.give_up"] });
  form.append(el("div", { class: "actions" }, checkBtn, giveUp, el("span", { class: "attempts hint" })));
  card.append(
    head,
    el("div", { class: "prompt", html: view.prompt }),
    form,
    el("div", { class: "feedback", role: "status", "aria-live": "polite" }),
    el("ul", { class: "hints", hidden: true }),
    el("div", { class: "solution", hidden: true }),
  );

  const url = `/api/lessons/${encodeURIComponent(lesson)}/exercises/${encodeURIComponent(view.id)}/check`;
  const send = async (answer, attempts, give_up) =>
    api(url, { method: "POST", body: { seed: progress.seed, answer, attempts: Math.max(1, attempts), give_up, lang } });

  const fail = (exc) => {
    const fb = card.querySelector(".feedback");
    fb.dataset.status = "invalid";
    fb.textContent = ui["page.error"].replace("{detail}", exc.message || ui["page.offline"]);
  };

  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const rec = getRecord(progress, lesson, view.id) || { wrong: 0 };
    const answer = readAnswer(card, view);
    checkBtn.disabled = true;
    try {
      const already = rec.solved || rec.revealed;
      const res = await send(answer, (rec.wrong || 0) + 1, Boolean(rec.revealed));
      if (res.status !== "invalid") {
        const next = { ...rec, answer };
        if (res.correct) next.solved = true;
        else if (!already) next.wrong = (rec.wrong || 0) + 1;
        if (!res.correct && res.solution) next.revealed = true;
        putRecord(progress, lesson, view.id, next);
        setState(card, next, ui);
        onProgress();
      }
      showResult(card, view, res, ui);
    } catch (exc) {
      fail(exc);
    } finally {
      checkBtn.disabled = false;
    }
  });

  giveUp.addEventListener("click", async () => {
    if (!window.confirm(ui["ex.give_up_confirm"])) return;
    const rec = getRecord(progress, lesson, view.id) || { wrong: 0 };
    const answer = readAnswer(card, view);
    try {
      const res = await send(answer, rec.wrong || 1, true);
      const next = { ...rec, answer, revealed: !rec.solved };
      putRecord(progress, lesson, view.id, next);
      setState(card, next, ui);
      showResult(card, view, res, ui);
      onProgress();
    } catch (exc) {
      fail(exc);
    }
  });

  // restore after a reload: same answer, same attempt count → the same feedback from the server
  const rec = getRecord(progress, lesson, view.id);
  setState(card, rec, ui);
  if (rec?.answer) {
    restoreAnswer(card, view, rec.answer);
    send(rec.answer, rec.solved ? rec.wrong + 1 : rec.wrong || 1, Boolean(rec.revealed && !rec.solved))
      .then((res) => showResult(card, view, res, ui))
      .catch(fail);
  }
  return card;
}

export async function loadExercises(ctx) {
  const list = document.getElementById("exercise-list");
  list.setAttribute("aria-busy", "true");
  try {
    const views = await api(
      `/api/lessons/${encodeURIComponent(ctx.lesson)}/exercises?seed=${encodeURIComponent(ctx.progress.seed)}&lang=${ctx.lang}`,
    );
    list.replaceChildren(...views.map((v) => renderExercise(v, ctx)));
    typeset(list);
  } catch (exc) {
    list.replaceChildren(el("p", { class: "error-line", text: ctx.ui["page.error"].replace("{detail}", exc.message) }));
  } finally {
    list.setAttribute("aria-busy", "false");
  }
}
