// The lecture's notation in the browser, read from static/notation.json (the one table; Python reads the
// same file in app/notation.py): quantities of the recursion, the torque parts, the joint variable.
//
//   const N = await loadNotation();
//   N.FORWARD            → ["omega", "omegad", "vd", "vd_c", "f_c", "n_c"]
//   N.symbolPlain("vd_c", 1) → "¹v̇C₁";   N.symbolTex("f", 2) → "{}^{2}\\vec f_{2}"
//   N.parts.gravity.colour, N.PART_ORDER, N.partTex("gravity")

const SUP = "⁰¹²³⁴⁵⁶⁷⁸⁹";
const SUB = "₀₁₂₃₄₅₆₇₈₉";
export const sup = (n) => String(n).replace(/\d/g, (d) => SUP[d]).replace("-", "⁻");
export const sub = (n) => String(n).replace(/\d/g, (d) => SUB[d]);

let cache = null;

/** Build the helpers from the JSON table (exported for tests and for pages that already hold the JSON). */
export function makeNotation(data) {
  const byOrder = (a, b) => a.order - b.order;
  const quantities = Object.fromEntries(data.quantities.map((q) => [q.key, q]));
  const FORWARD = data.quantities.filter((q) => q.pass === "forward").sort(byOrder).map((q) => q.key);
  const BACKWARD = data.quantities.filter((q) => q.pass === "backward").sort(byOrder).map((q) => q.key);
  const partList = data.parts.slice().sort(byOrder);
  const parts = Object.fromEntries(partList.map((p) => [p.key, p]));
  const fill = (tpl, i) => tpl.replaceAll("{next}", String(i + 1)).replaceAll("{i}", String(i));
  return {
    data,
    quantities,
    FORWARD,
    BACKWARD,
    parts,
    PART_ORDER: partList.map((p) => p.key),
    DEFAULT_PARTS: data.default_parts.slice(),
    /** Key of each part in a `dynamics` message (the total is `tau` there). */
    MESSAGE_KEY: Object.fromEntries(partList.map((p) => [p.key, p.message_key])),
    COLOURS: Object.fromEntries(partList.map((p) => [p.key, p.colour])),
    QUANTITY_COLOURS: Object.fromEntries(data.quantities.map((q) => [q.key, q.colour])),
    /** The lecture's TeX symbol of a quantity at index i (backward tau at i is τ_{i+1}). */
    symbolTex: (key, i) => fill(quantities[key].tex, i),
    /** Plain text for lists and labels: ¹v̇C₁, ²f₂, τ₃. */
    symbolPlain(key, i) {
      const q = quantities[key];
      if (q.scalar) return `${q.plain}${sub(i + 1)}`;
      return `${sup(i)}${q.plain}${q.centre ? "C" : ""}${sub(i)}`;
    },
    unit: (key, prismatic = false) => (prismatic && quantities[key].unit.si_prismatic) || quantities[key].unit.si,
    name(key, lang, i = 0, prismatic = false) {
      const q = quantities[key];
      const text = ((prismatic && q.name_prismatic) || q.name)[lang] ?? q.name.en;
      return text.replaceAll("{next}", String(i + 1)).replaceAll("{sub}", sub(i + 1));
    },
    /** The part's formula in TeX, in the lecture's notation (θ). */
    partTex: (key) => parts[key].tex,
    partLabel: (key, lang) => parts[key].label[lang] ?? parts[key].label.en,
  };
}

/** The notation table (fetched once per page). */
export async function loadNotation() {
  if (!cache) {
    cache = fetch("/static/notation.json").then(async (res) => {
      if (!res.ok) throw new Error(`notation.json: HTTP ${res.status}`);
      return makeNotation(await res.json());
    });
  }
  return cache;
}
