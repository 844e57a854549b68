// The lecture sequences in the lab's side panel (group #sequence): choose or start a sequence, save the
// lab's current state as a named entry, show an entry, step (next/prev: PageDown/PageUp in
// js/lab/present.js), export and import a file, copy a link. Data and formats: js/lab/sequence.js.
//
// Test hooks: #sequence [data-seq="select" | "name" | "save" | "new" | "delete" | "export" | "import" |
// "import-file" | "link" | "entries"], each entry li[data-index] (current: [aria-current="step"]), and
// window.__robodynSequence = {store, current(), go(i), next(), prev(), exportFile(), link()}.

import { t, apply as applyI18n } from "../i18n.js";
import {
  SequenceStore,
  active,
  decodeSequence,
  encodeSequence,
  entryLink,
  importError,
  parseSequence,
  sequenceFile,
} from "./sequence.js";

const el = (tag, props = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "dataset") Object.assign(e.dataset, v);
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  e.append(...children.filter(Boolean));
  return e;
};

/**
 * The sequences of the lab page. `host` = {link() → the lab's current URL (path and query),
 * show(link) → shows a state (in place, or loads the page of another robot), toast(text)}.
 */
export class SequencePanel {
  constructor(box, host) {
    this.box = box;
    this.host = host;
    this.store = new SequenceStore();
    const a = active.get();
    this.seq = (a && this.store.get(a.id)) || this.store.sequences[0] || null;
    this.index = a && this.seq && a.id === this.seq.id ? a.index : -1;
    this.listeners = new Set();
    this.build();
    this.render();
    window.__robodynSequence = {
      store: this.store,
      current: () => ({ id: this.seq?.id ?? null, name: this.seq?.name ?? null, index: this.index, count: this.count }),
      go: (i) => this.go(i),
      next: () => this.next(),
      prev: () => this.prev(),
      exportFile: () => (this.seq ? sequenceFile(this.seq) : null),
      link: () => this.link(),
    };
  }

  get count() {
    return this.seq ? this.seq.entries.length : 0;
  }

  /** Called with {name, index, count, entry} after every change of the sequence or of the entry shown. */
  onChange(cb) {
    this.listeners.add(cb);
    return () => this.listeners.delete(cb);
  }

  build() {
    const b = this.box;
    b.replaceChildren();
    this.select = el("select", { dataset: { seq: "select" }, onchange: () => this.choose(this.select.value) });
    this.nameField = el("input", { type: "text", dataset: { seq: "name", i18nPlaceholder: "seq.entry_name" } });
    this.nameField.addEventListener("keydown", (ev) => {
      if (ev.key === "Enter") this.saveCurrent();
    });
    this.list = el("ol", { class: "seq-entries", dataset: { seq: "entries" } });
    this.file = el("input", { type: "file", accept: ".json,application/json", hidden: "", dataset: { seq: "import-file" } });
    this.file.addEventListener("change", () => this.importFile());
    this.errorEl = el("p", { class: "seq-error", role: "alert", hidden: "" });
    const btn = (key, seq, onclick, extra = {}) =>
      el("button", { type: "button", class: "btn small", dataset: { seq, i18n: key }, onclick, ...extra }, t(key));
    this.delBtn = btn("seq.delete", "delete", () => this.deleteSequence());
    this.exportBtn = btn("seq.export", "export", () => this.exportFile());
    this.linkBtn = btn("seq.link", "link", () => this.copyLink());
    b.append(
      el("h2", { dataset: { i18n: "seq.title" } }, t("seq.title")),
      el("p", { class: "hint", dataset: { i18n: "seq.hint" } }, t("seq.hint")),
      el("div", { class: "seq-row" }, this.select, btn("seq.new", "new", () => this.newSequence()), this.delBtn),
      this.list,
      el("div", { class: "seq-row" }, this.nameField, btn("seq.save", "save", () => this.saveCurrent(), { class: "btn small primary" })),
      el("div", { class: "seq-row" }, this.exportBtn, btn("seq.import", "import", () => this.file.click()), this.linkBtn, this.file),
      this.errorEl,
    );
    applyI18n(b);
  }

  render() {
    this.select.replaceChildren(
      ...(this.store.sequences.length ? [] : [el("option", { value: "" }, t("seq.none"))]),
      ...this.store.sequences.map((s) => el("option", { value: s.id }, s.name)),
    );
    if (this.seq) this.select.value = this.seq.id;
    this.delBtn.disabled = this.exportBtn.disabled = this.linkBtn.disabled = !this.seq;
    const entries = this.seq ? this.seq.entries : [];
    this.list.replaceChildren(
      ...entries.map((e, i) =>
        el(
          "li",
          { dataset: { index: String(i) }, ...(i === this.index ? { "aria-current": "step" } : {}) },
          el("button", { type: "button", class: "seq-go", title: e.link, onclick: () => this.go(i) }, e.name),
          el("button", { type: "button", class: "seq-remove", "aria-label": t("seq.remove_entry"), title: t("seq.remove_entry"), onclick: () => this.removeEntry(i) }, "✕"),
        ),
      ),
    );
    if (!entries.length) this.list.append(el("li", { class: "hint" }, t(this.seq ? "seq.empty" : "seq.none_hint")));
    this.nameField.placeholder = t("seq.entry_default", { n: this.count + 1 });
    const info = this.info();
    for (const cb of this.listeners) cb(info);
  }

  /** {name, index, count, entry} of the sequence and the entry shown (index −1: none yet). */
  info() {
    return { name: this.seq?.name ?? null, index: this.index, count: this.count, entry: this.seq?.entries[this.index] ?? null };
  }

  relabel() {
    applyI18n(this.box);
    this.render();
  }

  setActive() {
    active.set(this.seq && this.index >= 0 ? { id: this.seq.id, index: this.index } : this.seq ? { id: this.seq.id, index: -1 } : null);
  }

  persist() {
    if (!this.store.save()) this.showError(t("seq.storage_full"));
  }

  showError(text) {
    this.errorEl.hidden = !text;
    this.errorEl.textContent = text || "";
  }

  // ---- editing -----------------------------------------------------------------------------------
  choose(id) {
    this.seq = this.store.get(id);
    this.index = -1;
    this.setActive();
    this.render();
  }

  newSequence() {
    this.seq = this.store.add(t("seq.new_name", { n: this.store.sequences.length + 1 }));
    this.index = -1;
    this.setActive();
    this.render();
  }

  deleteSequence() {
    if (!this.seq || !confirm(t("seq.delete_confirm", { name: this.seq.name }))) return;
    this.store.remove(this.seq.id);
    this.seq = this.store.sequences[0] || null;
    this.index = -1;
    this.setActive();
    this.render();
  }

  /** The lab's current state as a new entry (after the one shown, else at the end). */
  saveCurrent() {
    if (!this.seq) this.seq = this.store.add(t("seq.new_name", { n: this.store.sequences.length + 1 }));
    const name = this.nameField.value.trim() || t("seq.entry_default", { n: this.count + 1 });
    const at = this.index >= 0 ? this.index + 1 : this.count;
    this.seq.entries.splice(at, 0, { name, link: entryLink(this.host.link()) });
    this.index = at;
    this.nameField.value = "";
    this.persist();
    this.setActive();
    this.render();
    this.host.toast(t("seq.saved", { name, n: at + 1, seq: this.seq.name }));
  }

  removeEntry(i) {
    this.seq.entries.splice(i, 1);
    if (this.index >= this.count) this.index = this.count - 1;
    else if (i < this.index) this.index -= 1;
    this.persist();
    this.setActive();
    this.render();
  }

  // ---- stepping ----------------------------------------------------------------------------------
  /** Show entry i of the current sequence; false when there is none. */
  async go(i) {
    if (!this.seq || i < 0 || i >= this.count) return false;
    this.index = i;
    this.setActive();
    this.render();
    await this.host.show(this.seq.entries[i].link);
    return true;
  }

  next() {
    return this.go(this.index + 1);
  }

  /** The previous entry (at the first: that one again, e.g. after the lab was changed by hand). */
  prev() {
    return this.go(Math.max(0, this.index - 1));
  }

  // ---- files and links -----------------------------------------------------------------------------
  exportFile() {
    if (!this.seq) return;
    const blob = new Blob([sequenceFile(this.seq)], { type: "application/json" });
    const a = el("a", { href: URL.createObjectURL(blob), download: `${this.seq.name.replace(/[^\p{L}\p{N}_-]+/gu, "_") || "sequence"}.json` });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  }

  async importFile() {
    const f = this.file.files[0];
    this.file.value = "";
    if (!f) return;
    try {
      this.adopt(parseSequence(JSON.parse(await f.text())));
      this.showError(null);
    } catch (exc) {
      this.showError(importError("seq.bad_file", exc));
    }
  }

  /** An imported sequence becomes the current one (nothing is shown until the first step). */
  adopt(seq) {
    this.seq = this.store.import(seq);
    this.index = -1;
    this.setActive();
    this.render();
    this.host.toast(t("seq.imported", { name: this.seq.name, n: this.count }));
  }

  /** The link that imports the current sequence: the lab's URL of its first entry with `sequence=`. */
  async link() {
    if (!this.seq) return null;
    const first = this.seq.entries[0]?.link || entryLink(this.host.link());
    const sep = first.includes("?") ? "&" : "?";
    return `${location.origin}${first}${sep}sequence=${await encodeSequence(this.seq)}`;
  }

  async copyLink() {
    const url = await this.link();
    if (!url) return;
    try {
      await navigator.clipboard.writeText(url);
      this.host.toast(t("seq.link_copied"));
    } catch {
      this.host.copyManually(url);
    }
  }

  /** A `sequence` value from the page's link: import it and show its first entry. */
  async openLink(value) {
    try {
      this.adopt(await decodeSequence(value));
      this.showError(null);
      if (this.count) await this.go(0);
    } catch (exc) {
      this.showError(importError("seq.bad_link", exc));
    }
  }
}
