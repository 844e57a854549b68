// The torque parts and their colours, defined once in static/parts.json (also read by the viewer).

let cache = null;

export async function loadParts() {
  if (!cache) {
    const res = await fetch("/static/parts.json");
    if (!res.ok) throw new Error(`parts.json: HTTP ${res.status}`);
    cache = await res.json();
  }
  return cache;
}

/** Key of each part in a `dynamics` message (the total is called `tau` there). */
export const MESSAGE_KEY = {
  total: "tau",
  inertial: "inertial",
  coriolis: "coriolis",
  gravity: "gravity",
  friction: "friction",
  tool: "tool",
};

/** The part's formula in TeX, in the lecture's notation (θ) for German and q for English. */
export function partTex(part, lang) {
  const q = lang === "de" ? "\\theta" : "q";
  return {
    total: "\\tau",
    inertial: `M(${q})\\ddot{${q}}`,
    coriolis: `n(${q},\\dot{${q}})`,
    gravity: `g(${q})`,
    friction: `R\\dot{${q}}`,
    tool: "J^{T}(f_N,n_N)",
  }[part];
}
