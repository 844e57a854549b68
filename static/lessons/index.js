// The lesson list (/lessons): progress per lesson from this browser's localStorage.

import { load, bindStudentBar, bindLangButtons, showMessage, solvedCount } from "./progress.js";

const data = JSON.parse(document.getElementById("lesson-data").textContent);
bindLangButtons(data.lang);
const progress = load();

function update() {
  for (const l of data.lessons) {
    const li = document.querySelector(`li[data-lesson="${l.id}"] .progress`);
    if (!li) continue;
    const done = solvedCount(progress, l.id, l.exercises);
    li.textContent = data.ui["page.progress_n"].replace("{done}", done).replace("{total}", l.exercises.length);
    li.dataset.done = String(done === l.exercises.length && done > 0);
  }
}

bindStudentBar(progress, data.ui, { message: showMessage, onChange: update });
update();
