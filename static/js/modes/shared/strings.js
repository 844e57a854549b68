// Register a module's own UI strings with i18n.js.
//
// i18n.js fetches static/i18n/<lang>.json only when it has no dictionary for that language yet, and
// addStrings() creates one: adding strings for a language that was not loaded (German while the page
// is in English) would leave that dictionary without the page's own strings after a switch. So the
// base JSON is merged in first (the browser has it cached; merging it twice changes nothing).

import { LANGS, addStrings } from "../../i18n.js";

const base = new Map(); // lang → Promise<object>

function baseStrings(lang) {
  if (!base.has(lang)) {
    base.set(
      lang,
      fetch(`/static/i18n/${lang}.json`)
        .then((r) => (r.ok ? r.json() : {}))
        .catch(() => ({})),
    );
  }
  return base.get(lang);
}

/** `await registerStrings({de: {...}, en: {...}})`: the strings are usable with t() afterwards. */
export async function registerStrings(byLang) {
  await Promise.all(
    LANGS.map(async (lang) => {
      const json = await baseStrings(lang);
      addStrings({ [lang]: { ...json, ...(byLang[lang] || {}) } });
    }),
  );
}
