// UI strings in German and English (static/i18n/{de,en}.json).
//
// The language is `?lang=de|en` if given (for this page only: a lecturer's link does not change a
// student's preference), else localStorage["robodyn.lang"], else the browser's language.
// Elements carry `data-i18n="key"` (text), `data-i18n-title`, `data-i18n-placeholder`,
// `data-i18n-aria-label`; `apply()` fills them. A "robodyn:lang" event tells dynamic parts to
// re-render after `setLang()`.

import { pageParam } from "./url.js";

export const LANGS = ["de", "en"];
const STORAGE_KEY = "robodyn.lang";

const dicts = {};
let current = "en";

function storedLang() {
  try {
    return localStorage.getItem(STORAGE_KEY);
  } catch {
    return null; // storage disabled (private mode, file://)
  }
}

export function detectLang(search = location.search) {
  const fromUrl = pageParam("lang", search);
  if (LANGS.includes(fromUrl)) return fromUrl;
  const stored = storedLang();
  if (LANGS.includes(stored)) return stored;
  const nav = (navigator.language || "en").slice(0, 2).toLowerCase();
  return LANGS.includes(nav) ? nav : "en";
}

const fetched = new Set(); // languages whose JSON was loaded (addStrings may create a dictionary first)

async function load(lang) {
  if (!fetched.has(lang)) {
    const res = await fetch(`/static/i18n/${lang}.json`);
    if (!res.ok) throw new Error(`i18n/${lang}.json: HTTP ${res.status}`);
    dicts[lang] = { ...(await res.json()), ...(dicts[lang] || {}) };
    fetched.add(lang);
  }
  return dicts[lang];
}

export async function initI18n() {
  current = detectLang();
  await Promise.all([load(current), load("en")]);
  document.documentElement.lang = current;
  apply();
  return current;
}

/** Add strings (e.g. a lab mode's own) to the dictionaries: `addStrings({de: {...}, en: {...}})`. */
export function addStrings(byLang) {
  for (const [lang, entries] of Object.entries(byLang)) dicts[lang] = { ...(dicts[lang] || {}), ...entries };
}

export function getLang() {
  return current;
}

/** The string for `key` with `{name}` placeholders filled from `params` (`key_one` when params.n is 1). */
export function t(key, params = {}) {
  if (params.n === 1 && (dicts[current]?.[`${key}_one`] ?? dicts.en?.[`${key}_one`]) !== undefined) key = `${key}_one`;
  let s = dicts[current]?.[key] ?? dicts.en?.[key];
  if (s === undefined) {
    console.warn(`i18n: missing key ${key}`);
    s = key;
  }
  return s.replace(/\{(\w+)\}/g, (m, name) => (name in params ? String(params[name]) : m));
}

export function apply(root = document) {
  for (const el of root.querySelectorAll("[data-i18n]")) el.textContent = t(el.dataset.i18n);
  for (const [attr, key] of [
    ["title", "i18nTitle"],
    ["placeholder", "i18nPlaceholder"],
    ["aria-label", "i18nAriaLabel"],
  ]) {
    for (const el of root.querySelectorAll(`[data-i18n-${attr}]`)) el.setAttribute(attr, t(el.dataset[key]));
  }
  for (const btn of root.querySelectorAll("[data-lang-button]")) {
    const on = btn.dataset.langButton === current;
    btn.setAttribute("aria-pressed", String(on));
  }
}

export async function setLang(lang, { persist = true } = {}) {
  if (!LANGS.includes(lang)) return;
  await load(lang);
  current = lang;
  if (persist) {
    try {
      localStorage.setItem(STORAGE_KEY, lang);
    } catch {
      /* storage disabled: the switch still works for this page */
    }
  }
  document.documentElement.lang = lang;
  apply();
  window.dispatchEvent(new CustomEvent("robodyn:lang", { detail: { lang } }));
}

/** Wire the DE/EN buttons (`<button data-lang-button="de">`) inside `root`. */
export function bindLangButtons(root = document) {
  for (const btn of root.querySelectorAll("[data-lang-button]")) {
    btn.addEventListener("click", () => setLang(btn.dataset.langButton));
  }
}

// The server's error texts are English. For the messages a student meets most (bad joint values, a
// joint beyond its range), a German rendering; anything else is shown as the server wrote it. The server
// counts joints as the page does: "joint 3: q = …" (app/api/state.py).
const deWhere = (where) => where.replace(/^joint (\d+)$/, "Gelenk $1");
const DETAIL_DE = [
  [/^(.+?): (\w+) = (\S+)((?: \S+)?) is outside the allowed range \[(\S+), (\S+)\]((?: \S+)?)$/,
    (m) => `${deWhere(m[1])}: ${m[2]} = ${m[3]}${m[4]} liegt außerhalb des zulässigen Bereichs [${m[5]}, ${m[6]}]${m[7]}`],
  [/^(.+?): (\w+) is not a finite number \(NaN or infinity\)$/,
    (m) => `${deWhere(m[1])}: ${m[2]} ist keine endliche Zahl (NaN oder unendlich)`],
  [/^joint (\d+): q = (\S+) (\S+) is outside the joint's range \[(\S+), (\S+)\] (\S+)$/,
    (m) => `Gelenk ${m[1]}: q = ${m[2]} ${m[3]} liegt außerhalb des Gelenkbereichs [${m[4]}, ${m[5]}] ${m[6]}`],
  [/^(\w[\w.]*) = (\S+)((?: \S+)?) is outside the allowed range \[(\S+), (\S+)\]((?: \S+)?)$/,
    (m) => `${m[1]} = ${m[2]}${m[3]} liegt außerhalb des zulässigen Bereichs [${m[4]}, ${m[5]}]${m[6]}`],
  [/^(\w[\w.]*) must have (\d+) entries, got (.+)$/,
    (m) => `${m[1]} muss ${m[2]} Einträge haben, hat aber ${m[3]}`],
  [/^(\w[\w.]*) is missing; expected (\d+) numbers$/, (m) => `${m[1]} fehlt; erwartet werden ${m[2]} Zahlen`],
  [/^unknown robot '(.*)'$/, (m) => `unbekannter Roboter '${m[1]}'`],
  [/^unknown session '(.*)'$/, (m) => `unbekannte Sitzung '${m[1]}'`],
  [/^motor model on: the reflected rotor inertia Jm·G² is in M\(q\), the viscous B·G² in R$/,
    () => "Motormodell an: die reflektierte Rotorträgheit Jm·G² ist in M(θ), die viskose Reibung B·G² in R"],
  [/^motor data given but not used \(motor model off\): rigid-body dynamics only$/,
    () => "Motordaten vorhanden, aber nicht verwendet (Motormodell aus): nur die Starrkörperdynamik"],
  [/^(.+): Coulomb friction Tc is not modelled \(only the viscous B·G²\)$/,
    (m) => `${m[1]}: Coulomb-Reibung Tc wird nicht modelliert (nur die viskose B·G²)`],
];

/** A server error text in the page's language (German for the common cases, else unchanged). */
export function translateDetail(detail) {
  if (current !== "de" || typeof detail !== "string") return detail;
  for (const [re, fn] of DETAIL_DE) {
    const m = detail.match(re);
    if (m) return fn(m);
  }
  return detail;
}

