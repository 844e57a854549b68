// A student's progress, kept in this browser only (localStorage), with export/import as a JSON file.
//
// Shape (version 1):
//   { app: "robodyn-lab", kind: "lesson-progress", version: 1, seed: "482913",
//     records: { "<seed>|<lesson>/<exercise>": { answer, wrong, solved, revealed, updated } } }
// `answer` is the last answer sent (so a reload shows it again and re-asks the server for the
// feedback, in the page's language); `wrong` counts wrong attempts (it decides the hints);
// `solved`/`revealed` say how the exercise ended. The server keeps nothing, so nothing is lost when
// it restarts.

const KEY = "robodyn.lessons.v1";
const SEED_RE = /^[A-Za-z0-9_-]{1,40}$/;

let memory = null; // fallback when storage is disabled
export let storageWorks = true;

function blank() {
  return { app: "robodyn-lab", kind: "lesson-progress", version: 1, seed: newSeed(), records: {} };
}

export function newSeed() {
  const a = new Uint32Array(1);
  crypto.getRandomValues(a);
  return String(100000 + (a[0] % 900000));
}

export function validSeed(s) {
  return typeof s === "string" && SEED_RE.test(s);
}

export function load() {
  if (memory) return memory;
  let p = null;
  try {
    const raw = localStorage.getItem(KEY);
    p = raw ? JSON.parse(raw) : null;
  } catch {
    storageWorks = false;
  }
  if (!isProgress(p)) {
    p = blank();
    save(p);
  }
  memory = p;
  return p;
}

export function save(p) {
  memory = p;
  try {
    localStorage.setItem(KEY, JSON.stringify(p));
    storageWorks = true;
  } catch {
    storageWorks = false;
  }
}

export function isProgress(p) {
  return (
    p &&
    typeof p === "object" &&
    p.kind === "lesson-progress" &&
    p.version === 1 &&
    validSeed(p.seed) &&
    p.records &&
    typeof p.records === "object"
  );
}

export const recordKey = (seed, lesson, exercise) => `${seed}|${lesson}/${exercise}`;

export function getRecord(p, lesson, exercise) {
  return p.records[recordKey(p.seed, lesson, exercise)] || null;
}

export function putRecord(p, lesson, exercise, rec) {
  p.records[recordKey(p.seed, lesson, exercise)] = { ...rec, updated: new Date().toISOString() };
  save(p);
}

export function setSeed(p, seed) {
  if (!validSeed(seed)) return false;
  p.seed = seed;
  save(p);
  return true;
}

/** Solved count for one lesson's exercise ids under the current seed. */
export function solvedCount(p, lesson, exerciseIds) {
  return exerciseIds.filter((e) => getRecord(p, lesson, e)?.solved).length;
}

export function exportFile(p) {
  const blob = new Blob([JSON.stringify({ ...p, exported: new Date().toISOString() }, null, 1)], {
    type: "application/json",
  });
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = `robodyn-progress-${p.seed}.json`;
  document.body.append(a);
  a.click();
  setTimeout(() => {
    URL.revokeObjectURL(a.href);
    a.remove();
  }, 1000);
}

/** Merge an exported file into the stored progress (newer record wins); returns the number of
 *  records taken over, or -1 if the file is not progress. The file's seed becomes the current seed. */
export async function importFile(p, file) {
  let data;
  try {
    data = JSON.parse(await file.text());
  } catch {
    return -1;
  }
  if (!isProgress(data)) return -1;
  let n = 0;
  for (const [k, rec] of Object.entries(data.records)) {
    if (!rec || typeof rec !== "object" || !/^[A-Za-z0-9_-]{1,40}\|[a-z0-9-]+\/[a-z0-9-]+$/.test(k)) continue;
    const mine = p.records[k];
    if (!mine || String(rec.updated || "") >= String(mine.updated || "")) {
      p.records[k] = rec;
      n += 1;
    }
  }
  p.seed = data.seed;
  save(p);
  return n;
}

/** Shared wiring of the seed line and the export/import buttons (lesson page and index). */
export function bindStudentBar(p, ui, { onChange, message }) {
  const seedEl = document.getElementById("seed-value");
  seedEl.textContent = p.seed;
  document.getElementById("seed-change").addEventListener("click", () => {
    const s = window.prompt(ui["page.seed_prompt"], p.seed);
    if (s === null) return;
    if (!setSeed(p, s.trim())) {
      message(ui["page.seed_invalid"], "error");
      return;
    }
    seedEl.textContent = p.seed;
    onChange();
  });
  document.getElementById("progress-export").addEventListener("click", () => exportFile(p));
  const input = document.getElementById("progress-import");
  input.addEventListener("change", async () => {
    const file = input.files?.[0];
    if (!file) return;
    const n = await importFile(p, file);
    input.value = "";
    if (n < 0) {
      message(ui["page.import_bad"], "error");
      return;
    }
    seedEl.textContent = p.seed;
    message(ui["page.import_ok"].replace("{n}", n), "ok");
    onChange();
  });
  if (!storageWorks) message(ui["page.storage_off"], "error");
}

/** DE/EN buttons: remember the choice and reload the page in that language. */
export function bindLangButtons(lang) {
  for (const btn of document.querySelectorAll("[data-lang-button]")) {
    btn.setAttribute("aria-pressed", String(btn.dataset.langButton === lang));
    btn.addEventListener("click", () => {
      const to = btn.dataset.langButton;
      try {
        localStorage.setItem("robodyn.lang", to);
      } catch {
        /* storage disabled: the URL still carries the language */
      }
      const u = new URL(location.href);
      u.searchParams.set("lang", to);
      location.assign(u.toString());
    });
  }
  // a link without ?lang follows the stored preference
  const u = new URL(location.href);
  if (!u.searchParams.get("lang")) {
    let stored = null;
    try {
      stored = localStorage.getItem("robodyn.lang");
    } catch {
      stored = null;
    }
    if ((stored === "de" || stored === "en") && stored !== lang) {
      u.searchParams.set("lang", stored);
      location.replace(u.toString());
    }
  }
}

export function showMessage(text, kind = "ok") {
  const el = document.getElementById("page-message");
  if (!el) return;
  el.textContent = text;
  el.dataset.kind = kind;
  el.hidden = !text;
}
