// The lessons' interactive figures. Each <div class="widget" data-widget="…" data-config="{…}"> gets
// its controls and drawing from one module in widgets/; the numbers come from /api/lessons/widgets/*
// (app.dynamics), except for the rotating-frame animation, which is plain kinematics drawn frame by
// frame. Colours of the torque parts come from the notation table (/static/js/notation.js).
//
// Hooks for tests: every number cell has data-value (full precision, SI); sliders are
// input[type=range][data-param="<name>"].

import { loadNotation } from "/static/js/notation.js";
import { el } from "/static/js/modes/shared/dom.js";

import { cuboidWidget } from "./widgets/cuboid.js";
import { eulerWidget } from "./widgets/euler.js";
import { geometryWidget } from "./widgets/geometry.js";
import { massMatrixWidget } from "./widgets/mass_matrix.js";
import { opcountsWidget } from "./widgets/opcounts.js";
import { rotatingFrame } from "./widgets/rotating_frame.js";

/** data-widget name → function(root, config, {lang, ui, notation}) */
const WIDGETS = {
  "rotating-frame": rotatingFrame,
  cuboid: cuboidWidget,
  geometry: geometryWidget,
  euler: eulerWidget,
  "mass-matrix": massMatrixWidget,
  opcounts: opcountsWidget,
};

/** Build every figure under `root`; a figure that fails shows its error instead. */
export async function initWidgets(root, ctx) {
  const nodes = [...root.querySelectorAll(".widget[data-widget]")].filter((n) => WIDGETS[n.dataset.widget]);
  if (!nodes.length) return;
  let notation;
  try {
    notation = await loadNotation();
  } catch (exc) {
    for (const node of nodes) node.replaceChildren(el("p", { class: "error-line", text: String(exc.message || exc) }));
    return;
  }
  for (const node of nodes) {
    let cfg = {};
    try {
      cfg = JSON.parse(node.dataset.config || "{}");
    } catch {
      cfg = {};
    }
    try {
      WIDGETS[node.dataset.widget](node, cfg, { ...ctx, notation });
      node.dataset.ready = "1";
    } catch (exc) {
      node.replaceChildren(el("p", { class: "error-line", text: String(exc.message || exc) }));
    }
  }
}
