// Lecture sequences: named lists of lab states to step through in a lecture (issue 11, item 4).
//
// An entry is {name, link}: `link` is the lab's own URL for that state (path and query, js/url.js: robot,
// q, q̇, q̈ exactly, switches, parts, frames, vectors, units, mode and the mode's keys such as the
// stepper's step, the camera when the URL has it), without the page keys lang/embed/viewer. So an entry
// reproduces whatever the URL reproduces, bit for bit, and a new URL key is in every new entry at once.
//
// Kept in localStorage["robodyn.sequences"] ({version, sequences: [{id, name, entries}]}); the one being
// stepped through (id, index) in sessionStorage["robodyn.sequence.active"], so that it survives the page
// load of an entry for another robot. Export: one JSON file (FILE_FORMAT) or a link, the lab's URL with
// `sequence=<the file, deflate-compressed, base64url>`; opening that link imports the sequence.

import { t } from "../i18n.js";

export const FILE_FORMAT = "robodyn-lab-sequence";
const STORE_KEY = "robodyn.sequences";
const ACTIVE_KEY = "robodyn.sequence.active";
const MAX_ENTRIES = 500;
const DROP = ["lang", "embed", "viewer", "sequence"]; // page keys that are not part of a state

/** The entry link of a lab URL (path and query): the page keys lang, embed, viewer, sequence dropped. */
export function entryLink(link) {
  const url = new URL(link, location.origin);
  const kept = url.search
    .slice(1)
    .split("&")
    .filter((kv) => kv && !DROP.includes(decodeURIComponent(kv.split("=")[0])));
  return url.pathname + (kept.length ? "?" + kept.join("&") : "");
}

/** A link of this lab (same origin, /lab/…), or an Error saying why not. */
function checkLink(link) {
  if (typeof link !== "string") return new Error("link is not a string");
  let url;
  try {
    url = new URL(link, location.origin);
  } catch {
    return new Error(`${link} is not a link`);
  }
  if (url.origin !== location.origin || !link.startsWith("/lab/") || !/^\/lab\/[^/]+\/?$/.test(url.pathname)) {
    return new Error(`${link} is not a link of this lab (/lab/<robot>?…)`);
  }
  return null;
}

/** A sequence from parsed JSON (a file or a link), checked: {name, entries: [{name, link}]}; throws. */
export function parseSequence(data) {
  if (!data || typeof data !== "object" || data.format !== FILE_FORMAT) {
    throw new Error(`expected a JSON object with "format": "${FILE_FORMAT}"`);
  }
  if (typeof data.name !== "string" || !data.name.trim()) throw new Error("the sequence has no name");
  if (!Array.isArray(data.entries) || data.entries.length > MAX_ENTRIES) {
    throw new Error(`"entries" must be a list of at most ${MAX_ENTRIES} states`);
  }
  const entries = data.entries.map((e, i) => {
    if (!e || typeof e.name !== "string") throw new Error(`entry ${i + 1} has no name`);
    const bad = checkLink(e.link);
    if (bad) throw new Error(`entry ${i + 1}: ${bad.message}`);
    return { name: e.name, link: e.link };
  });
  return { name: data.name.trim(), entries };
}

/** The file of a sequence (JSON text). */
export function sequenceFile(seq) {
  const entries = seq.entries.map((e) => ({ name: e.name, link: e.link }));
  return JSON.stringify({ format: FILE_FORMAT, version: 1, name: seq.name, entries }, null, 2) + "\n";
}

// ---- the link: the file, compressed (deflate-raw where the browser has CompressionStream), base64url
const b64url = (bytes) => {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
};
const unb64url = (text) => {
  const s = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
};
async function pipe(bytes, stream) {
  const out = new Blob([bytes]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

/** The value of the URL key `sequence` for `seq`: "z" + deflate-raw + base64url (or "j" + JSON). */
export async function encodeSequence(seq) {
  const json = new TextEncoder().encode(JSON.stringify(JSON.parse(sequenceFile(seq))));
  if (typeof CompressionStream === "function") return "z" + b64url(await pipe(json, new CompressionStream("deflate-raw")));
  return "j" + b64url(json);
}

/** The sequence in a `sequence` URL value; throws with a readable message. */
export async function decodeSequence(text) {
  let bytes;
  try {
    bytes = unb64url(text.slice(1));
    if (text[0] === "z") bytes = await pipe(bytes, new DecompressionStream("deflate-raw"));
    else if (text[0] !== "j") throw new Error();
  } catch {
    throw new Error("the link's sequence is damaged (cut off when it was copied?)");
  }
  let data;
  try {
    data = JSON.parse(new TextDecoder().decode(bytes));
  } catch {
    throw new Error("the link's sequence is not JSON");
  }
  return parseSequence(data);
}

// ---- storage ----------------------------------------------------------------------------------------
function readJson(storage, key, fallback) {
  try {
    return JSON.parse(storage.getItem(key)) ?? fallback;
  } catch {
    return fallback; // storage disabled or damaged
  }
}

/** The sequences of this browser (localStorage). */
export class SequenceStore {
  constructor() {
    const data = readJson(localStorage, STORE_KEY, {});
    this.sequences = Array.isArray(data.sequences) ? data.sequences.filter((s) => s && Array.isArray(s.entries)) : [];
  }

  save() {
    try {
      localStorage.setItem(STORE_KEY, JSON.stringify({ version: 1, sequences: this.sequences }));
      return true;
    } catch {
      return false;
    }
  }

  get(id) {
    return this.sequences.find((s) => s.id === id) || null;
  }

  /** A new sequence (a name not used yet: "name (2)" …); returns it. */
  add(name, entries = []) {
    let unique = name;
    for (let k = 2; this.sequences.some((s) => s.name === unique); k += 1) unique = `${name} (${k})`;
    const seq = { id: `s${Date.now().toString(36)}${Math.random().toString(36).slice(2, 6)}`, name: unique, entries };
    this.sequences.push(seq);
    this.save();
    return seq;
  }

  /** An imported sequence: the stored one with the same name and entries, or a new one. */
  import(seq) {
    const same = this.sequences.find((s) => s.name === seq.name && JSON.stringify(s.entries) === JSON.stringify(seq.entries));
    return same || this.add(seq.name, seq.entries);
  }

  remove(id) {
    this.sequences = this.sequences.filter((s) => s.id !== id);
    this.save();
  }
}

/** The sequence being stepped through in this tab: {id, index} or null. */
export const active = {
  get() {
    return readJson(sessionStorage, ACTIVE_KEY, null);
  },
  set(value) {
    try {
      if (value) sessionStorage.setItem(ACTIVE_KEY, JSON.stringify(value));
      else sessionStorage.removeItem(ACTIVE_KEY);
    } catch {
      /* the tab forgets it on reload */
    }
  },
};

/** A message of an i18n key for the error of an import (file or link). */
export function importError(key, exc) {
  return t(key, { detail: exc.message || String(exc) });
}
