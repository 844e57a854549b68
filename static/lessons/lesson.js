// A lesson page (/lessons/{id}?lang=de|en): the body comes rendered from the server (numbers filled in
// by app.dynamics); here: math typesetting, the interactive figures, the exercises and the progress.

import { load, bindStudentBar, bindLangButtons, showMessage, solvedCount } from "./progress.js";
import { loadExercises, typeset } from "./exercises.js";
import { initWidgets } from "./widgets.js";

const data = JSON.parse(document.getElementById("lesson-data").textContent);
const ui = data.ui;
window.__lessons = { ready: false, lesson: data.lesson, lang: data.lang };

bindLangButtons(data.lang);
const progress = load();

function updateBadge() {
  const done = solvedCount(progress, data.lesson, data.exercises);
  document.getElementById("progress-badge").textContent = ui["page.progress_n"]
    .replace("{done}", done)
    .replace("{total}", data.exercises.length);
}

const ctx = { lesson: data.lesson, lang: data.lang, ui, progress, onProgress: updateBadge };

bindStudentBar(progress, ui, {
  message: showMessage,
  onChange: async () => {
    updateBadge();
    await loadExercises(ctx);
  },
});

async function main() {
  typeset(document.getElementById("lesson-body"));
  await initWidgets(document.getElementById("lesson-body"), { lang: data.lang, ui });
  updateBadge();
  await loadExercises(ctx);
  window.__lessons.ready = true;
}

if (window.renderMathInElement) main();
else window.addEventListener("load", main, { once: true });
