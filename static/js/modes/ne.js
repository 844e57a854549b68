// The lab's Newton–Euler mode: the lecture's recursion one equation at a time (docs/LAB_PROTOCOL.md,
// "Newton–Euler stepper"). A lab mode as static/README.md ("Lab modes: the contract") describes it:
// activate(api, panel) / deactivate(), everything of the lab through `api`.
//
// The page sends {type: "stepper", <state fields>, step: k} over the lab websocket; the server answers
// with the summary and colours, and with the whole list of equation records whenever the state changed,
// and draws equation k in the 3D view (bold arrow at its anchor, the earlier results of the pass faint,
// the link being computed tinted). Leaving the mode sends step: null. The URL key `step`
// (pass.quantity.index, e.g. forward.vd.1) follows the step shown.
//
// Modules in ne/: stepper.js (protocol, navigation, URL key, render of a step), playback.js, keys.js,
// export.js, steps.js (step keys, symbols, values as TeX), strings.js (UI strings), render/* (layout,
// navigation, result and inputs, side boxes and summary, equations).

import { addStrings } from "../i18n.js";
import { STRINGS } from "./ne/strings.js";
import { Stepper } from "./ne/stepper.js";

addStrings(STRINGS);

let current = null;
let stringsReady = null;
let generation = 0; // a deactivate() while activate() still loads its CSS cancels that activation

export async function activate(api, panel) {
  const gen = ++generation;
  current?.destroy({ leave: false });
  current = null;
  await Promise.all([ensureCss(), ensureStrings()]);
  if (gen !== generation) return;
  const stepper = new Stepper(api, panel);
  current = stepper;
  await stepper.start();
}

export function deactivate() {
  generation += 1;
  current?.destroy({ leave: true });
  current = null;
}

function ensureCss() {
  let link = document.querySelector("link[data-ne-css]");
  if (link) return Promise.resolve();
  link = document.createElement("link");
  link.rel = "stylesheet";
  link.href = "/static/css/ne.css";
  link.dataset.neCss = "";
  const loaded = new Promise((resolve) => {
    link.addEventListener("load", resolve, { once: true });
    link.addEventListener("error", resolve, { once: true });
    setTimeout(resolve, 3000);
  });
  document.head.append(link);
  return loaded;
}

/**
 * addStrings() creates a language's dictionary; i18n.js then believes that language is loaded and
 * would not fetch its JSON when the user switches to it. So both dictionaries are merged in here
 * together with this mode's strings (the files are cached; the values are the same).
 */
function ensureStrings() {
  stringsReady ||= Promise.all(
    ["de", "en"].map(async (lang) => {
      try {
        const res = await fetch(`/static/i18n/${lang}.json`);
        if (res.ok) addStrings({ [lang]: { ...(await res.json()), ...STRINGS[lang] } });
      } catch {
        /* offline: this mode's own strings are there already */
      }
    }),
  );
  return stringsReady;
}
