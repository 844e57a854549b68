// The start page: robots from GET /api/robots, lessons if GET /api/lessons answers, the language
// switch, "More robots" (GET /api/robots/catalog: example-robot-data's arms, loaded on first use) and
// "Add your own robot" (URDF, DH table, or a package as a folder or .zip → POST /api/robots; the server
// keeps it under a content-derived id; the reply's notes, warnings and candidate tips are shown).

import {
  api,
  ApiError,
  addUserRobot,
  downloadUrl,
  ensureRobot,
  loadUserRobots,
  removeUserRobot,
  uploadUserRobot,
} from "./api.js";
import { bindPackagePanel, describe } from "./upload.js";
import { initI18n, t, getLang, bindLangButtons, apply as applyI18n } from "./i18n.js";
import { jointIcon, jointString } from "./joints.js";
import { loadNotation } from "./notation.js";
import { followLang } from "./url.js";
import { tex } from "./math.js";
import { fmt, parseNumber } from "./format.js";
import { bindDhExtras, withDhExtras } from "./dh_form.js";

const $ = (sel) => document.querySelector(sel);

const page = {
  robots: [],
  details: {},
  lessons: null,
  mine: [],
  reposted: new Set(),
  notation: null,
  catalog: [],
  pkgFiles: null, // [{file, path}] chosen in the Package tab
  last: null, // what was sent last: {definition} or {files}, to send again with another tip
};

// ---- hero equation: each part in its colour -----------------------------------------------------
function renderEquation() {
  const N = page.notation;
  const plain = "τ = M(θ)θ̈ + n(θ,θ̇) + g(θ) + Rθ̇";
  if (!N) {
    $("#equation").textContent = plain; // notation.json did not load: the formula without colours
    return;
  }
  const term = (part) => `\\textcolor{${N.COLOURS[part]}}{${N.partTex(part)}}`;
  const src = `${term("total")} = ${term("inertial")} + ${term("coriolis")} + ${term("gravity")} + ${term("friction")}`;
  tex($("#equation"), src, { display: true, fallback: plain });
}

// ---- robot cards ------------------------------------------------------------------------------
function robotCard(robot, { user = false, reposted = false } = {}) {
  const a = document.createElement("a");
  a.className = "robot-card";
  a.href = `/lab/${encodeURIComponent(robot.id)}`;
  a.dataset.robot = robot.id;
  const joints = robot.joints || [];
  const desc = page.details[robot.id]?.description?.[getLang()] ?? "";
  const source = page.details[robot.id]?.source ?? robot.source;
  a.innerHTML = `
    <div class="card-top">
      <h3 class="robot-name"></h3>
    </div>
    <div class="jstring" title="${t("joint.types_title")}">
      <span class="icons">${joints.map((j) => `<span class="ji" title="${t(`joint.${j.type}`)}">${jointIcon(j.type)}</span>`).join("")}</span>
    </div>
    <div class="meta"><span class="dof"></span><code class="types"></code>${source ? `<span class="badge">${t(`start.source.${source}`)}</span>` : ""}</div>
    <p class="desc"></p>
    <span class="cta">${t("start.open_lab")} <span aria-hidden="true">→</span></span>`;
  a.querySelector(".robot-name").textContent = robot.names?.[getLang()] ?? robot.name;
  a.querySelector(".dof").textContent = t("start.dof", { n: robot.dof });
  a.querySelector(".types").textContent = jointString(joints);
  const p = a.querySelector(".desc");
  p.textContent = desc;
  p.hidden = !desc;
  if (user) {
    a.classList.add("user");
    if (reposted) {
      const note = document.createElement("span");
      note.className = "badge subtle";
      note.textContent = t("add.reposted");
      a.querySelector(".card-top").append(note);
    }
    const rm = document.createElement("button");
    rm.type = "button";
    rm.className = "link-btn remove";
    rm.textContent = t("add.remove");
    rm.addEventListener("click", (ev) => {
      ev.preventDefault();
      ev.stopPropagation();
      removeUserRobot(robot.id);
      renderMine();
    });
    const dl = document.createElement("button");
    dl.type = "button";
    dl.className = "link-btn download";
    dl.textContent = t("add.download");
    dl.title = t("add.download_title");
    dl.addEventListener("click", (ev) => {
      ev.preventDefault();
      ev.stopPropagation();
      const link = document.createElement("a");
      link.href = downloadUrl(robot.id);
      link.download = "";
      document.body.append(link);
      link.click();
      link.remove();
    });
    a.append(dl, rm);
  }
  return a;
}

function catalogCard(entry) {
  const a = document.createElement("a");
  a.className = "robot-card more";
  a.href = `/lab/${encodeURIComponent(entry.id)}`;
  a.dataset.robot = entry.id;
  a.innerHTML = `
    <div class="card-top"><h3 class="robot-name"></h3></div>
    <div class="meta"><span class="dof"></span><span class="badge subtle maker"></span></div>
    <p class="desc"><code class="file"></code></p>
    <span class="cta">${t("start.open_lab")} <span aria-hidden="true">→</span></span>`;
  a.querySelector(".robot-name").textContent = entry.name;
  a.querySelector(".dof").textContent = t("start.dof", { n: entry.dof });
  const maker = a.querySelector(".maker");
  maker.textContent = entry.maker;
  maker.hidden = !entry.maker;
  a.querySelector(".file").textContent = entry.file.split("/").pop();
  a.title = entry.file;
  return a;
}

function renderCatalog() {
  $("#more-section").hidden = page.catalog.length === 0;
  $("#more-grid").replaceChildren(...page.catalog.map(catalogCard));
}

async function loadCatalog() {
  try {
    page.catalog = await api("/api/robots/catalog");
  } catch {
    page.catalog = []; // an older server: no catalog, no section
  }
  renderCatalog();
}

function renderRobots() {
  const grid = $("#robot-grid");
  grid.replaceChildren(...page.robots.map((r) => robotCard(r)));
}

function renderMine() {
  page.mine = loadUserRobots();
  $("#mine-section").hidden = page.mine.length === 0;
  $("#mine-grid").replaceChildren(
    ...page.mine.map((r) => robotCard(r, { user: true, reposted: page.reposted.has(r.id) })),
  );
}

async function loadRobots() {
  const status = $("#robots-status");
  try {
    page.robots = await api("/api/robots");
    status.hidden = page.robots.length > 0;
    if (!page.robots.length) {
      status.dataset.i18n = "start.none";
      status.textContent = t("start.none");
    }
    renderRobots();
  } catch (exc) {
    status.removeAttribute("data-i18n");
    status.classList.add("error-line");
    status.textContent = t("start.load_error", { detail: exc.message });
    return;
  }
  // descriptions are in the per-robot records; fill them in when they arrive
  await Promise.all(
    page.robots.map(async (r) => {
      try {
        page.details[r.id] = await api(`/api/robots/${encodeURIComponent(r.id)}`);
      } catch {
        /* the card works without a description */
      }
    }),
  );
  renderRobots();
}

async function checkMine() {
  // robots of this browser a server does not know (another data folder): send them again; the same
  // definition gives the same id, so this never duplicates one
  for (const entry of loadUserRobots()) {
    try {
      const { id, reposted } = await ensureRobot(entry.id);
      if (reposted) page.reposted.add(id);
    } catch {
      /* shown as it is; the lab reports the error when opened */
    }
  }
  renderMine();
}

async function loadLessons() {
  try {
    const res = await fetch("/api/lessons");
    if (res.status !== 200) return;
    page.lessons = await res.json();
  } catch {
    return;
  }
  if (!Array.isArray(page.lessons)) return;
  $("#lessons-link").hidden = false;
  renderLessons();
}

function renderLessons() {
  if (!Array.isArray(page.lessons) || !page.lessons.length) return;
  $("#lessons-section").hidden = false;
  const lang = getLang();
  $("#lesson-list").replaceChildren(
    ...page.lessons.map((l) => {
      const li = document.createElement("li");
      const a = document.createElement("a");
      a.href = `/lessons/${encodeURIComponent(l.id)}?lang=${lang}`;
      const title = document.createElement("span");
      title.className = "lesson-title";
      title.textContent = (l.title && (l.title[lang] || l.title.en)) || l.id;
      a.append(title);
      const teaser = l.teaser && (l.teaser[lang] || l.teaser.en);
      if (teaser) {
        const p = document.createElement("span");
        p.className = "lesson-teaser";
        p.textContent = teaser;
        a.append(p);
      }
      li.append(a);
      return li;
    }),
  );
  $("#lessons-link").href = `/lessons?lang=${lang}`;
}

// ---- add a robot ------------------------------------------------------------------------------
const LECTURE_EXAMPLE = {
  name: "Lecture two-link arm (copy)",
  gravity: "y",
  rows: [
    { joint: "revolute", a: 1, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.5, 0, 0], lower: -180, upper: 180 },
    { joint: "revolute", a: 1, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.5, 0, 0], lower: -180, upper: 180 },
  ],
};
const COLS = ["a", "alpha", "d", "theta", "mass", "com0", "com1", "com2", "lower", "upper"];
const COL_LABEL = {
  a: "a", alpha: "α", d: "d", theta: "θ", mass: "m", com0: "u_C,x", com1: "u_C,y", com2: "u_C,z", lower: "lower", upper: "upper",
};

function dhRow(values) {
  const tr = document.createElement("tr");
  const v = { ...values, com0: values.com?.[0] ?? 0, com1: values.com?.[1] ?? 0, com2: values.com?.[2] ?? 0 };
  tr.innerHTML = `<th scope="row" class="rownum"></th>
    <td><select class="dh-type">
      <option value="revolute">R</option><option value="prismatic">P</option>
    </select></td>
    ${COLS.map((c) => `<td><input type="text" inputmode="decimal" class="dh-in" data-col="${c}" autocomplete="off"></td>`).join("")}
    <td><button type="button" class="icon-btn dh-remove">×</button></td>`;
  tr.querySelector(".dh-type").value = v.joint || "revolute";
  for (const c of COLS) tr.querySelector(`[data-col="${c}"]`).value = String(v[c] ?? 0);
  tr.querySelector(".dh-remove").addEventListener("click", () => {
    if ($("#dh-table tbody").rows.length > 1) tr.remove();
    numberRows();
  });
  tr.querySelector(".dh-type").addEventListener("change", (ev) => {
    // sensible default limits when the type changes: ±180° or ±0.5 m
    const pris = ev.target.value === "prismatic";
    tr.querySelector('[data-col="lower"]').value = pris ? "0" : "-180";
    tr.querySelector('[data-col="upper"]').value = pris ? "0.5" : "180";
  });
  return tr;
}

function numberRows() {
  [...$("#dh-table tbody").rows].forEach((tr, i) => {
    tr.querySelector(".rownum").textContent = String(i + 1);
    const rm = tr.querySelector(".dh-remove");
    rm.title = t("add.dh.remove_row", { i: i + 1 });
    rm.setAttribute("aria-label", rm.title);
  });
}

function loadExample(ex) {
  $("#dh-name").value = ex.name;
  $("#dh-gravity").value = ex.gravity;
  $("#dh-table tbody").replaceChildren(...ex.rows.map(dhRow));
  numberRows();
}

/** The DH definition from the table, or throws an Error with a readable message. */
function readDh() {
  const links = [...$("#dh-table tbody").rows].map((tr, i) => {
    const joint = tr.querySelector(".dh-type").value;
    const val = {};
    for (const c of COLS) {
      const input = tr.querySelector(`[data-col="${c}"]`);
      const v = parseNumber(input.value);
      input.classList.toggle("invalid", !Number.isFinite(v));
      if (!Number.isFinite(v)) throw new Error(t("add.bad_number", { row: i + 1, col: COL_LABEL[c], value: input.value }));
      val[c] = v;
    }
    const lim = joint === "revolute" ? Math.PI / 180 : 1;
    return withDhExtras({
      joint,
      a: val.a,
      alpha_deg: val.alpha,
      d: val.d,
      theta_deg: val.theta,
      mass: val.mass,
      com: [val.com0, val.com1, val.com2],
      lower: val.lower * lim,
      upper: val.upper * lim,
    }, i); // + inertia tensor and friction (js/dh_form.js)
  });
  return {
    dh: {
      name: $("#dh-name").value.trim() || t("add.dh.name_default"),
      gravity: $("#dh-gravity").value === "y" ? [0, -9.81, 0] : [0, 0, -9.81],
      links,
    },
  };
}

function showAddError(text) {
  const el = $("#add-error");
  el.textContent = text;
  el.hidden = !text;
  if (text) $("#add-success").hidden = true;
}

function bindAddForm() {
  for (const tab of document.querySelectorAll("[data-tab]")) {
    tab.addEventListener("click", () => {
      for (const other of document.querySelectorAll("[data-tab]")) {
        const on = other === tab;
        other.setAttribute("aria-selected", String(on));
        $(`#panel-${other.dataset.tab}`).hidden = !on;
      }
      showAddError("");
    });
  }
  $("#dh-add-row").addEventListener("click", () => {
    const rows = $("#dh-table tbody").rows;
    const last = rows[rows.length - 1];
    const tr = dhRow({ joint: "revolute", a: 0.5, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.25, 0, 0], lower: -180, upper: 180 });
    if (last) last.after(tr);
    else $("#dh-table tbody").append(tr);
    numberRows();
  });
  $("#dh-example").addEventListener("click", () => loadExample(LECTURE_EXAMPLE));
  bindDhExtras($("#dh-table"));
  $("#urdf-file").addEventListener("change", async (ev) => {
    const file = ev.target.files?.[0];
    if (!file) return;
    $("#urdf-text").value = await file.text();
    $("#urdf-file-info").textContent = t("add.urdf.loaded", { name: file.name, size: fmt(file.size / 1024, 1) });
  });
  $("#add-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    showAddError("");
    $("#add-messages").hidden = true;
    $("#tip-row").hidden = true;
    const mode = document.querySelector('[data-tab][aria-selected="true"]').dataset.tab;
    let definition;
    try {
      if (mode === "package") {
        if (!page.pkgFiles?.length) throw new Error(t("add.pkg.empty"));
        definition = null;
      } else if (mode === "urdf") {
        const text = $("#urdf-text").value.trim();
        if (!text) throw new Error(t("add.empty_urdf"));
        definition = { urdf: text };
      } else {
        definition = readDh();
      }
    } catch (exc) {
      showAddError(exc.message);
      return;
    }
    await send(definition ? { definition } : { files: page.pkgFiles });
  });
  $("#tip-select").addEventListener("change", (ev) => {
    if (page.last) send({ ...page.last, tip: ev.target.value });
  });
  bindPackagePanel({
    zone: $("#drop-zone"),
    fileInput: $("#pkg-file"),
    folderInput: $("#pkg-folder"),
    onFiles: (files) => {
      page.pkgFiles = files;
      $("#pkg-info").textContent = describe(files, t);
      showAddError("");
    },
  });
}

/** POST the robot ({definition} as JSON or {files} as a package; `tip` for a tree) and show the reply. */
async function send({ definition, files, tip }) {
  const submit = $("#add-submit");
  submit.disabled = true;
  $("#add-busy").hidden = false;
  try {
    const { entry, robot } = files
      ? await uploadUserRobot(files, { tip })
      : await addUserRobot(tip ? { ...definition, tip } : definition);
    page.last = files ? { files } : { definition };
    const ok = $("#add-success");
    ok.replaceChildren();
    ok.append(document.createTextNode(t("add.success", { name: entry.name, dof: entry.dof }) + " "));
    const link = document.createElement("a");
    link.href = `/lab/${encodeURIComponent(entry.id)}`;
    link.textContent = `${t("start.open_lab")} →`;
    ok.append(link);
    ok.hidden = false;
    showMessages(robot);
    renderMine();
  } catch (exc) {
    showAddError(t("add.error", { detail: exc instanceof ApiError ? exc.detail : exc.message }));
  } finally {
    submit.disabled = false;
    $("#add-busy").hidden = true;
  }
}

/** The server's notes (what it decided) and warnings (what is not drawn), and the tip choice of a tree. */
function showMessages(robot) {
  const list = $("#add-messages");
  const items = [
    ...(robot.warnings || []).map((text) => ["warning", text]),
    ...(robot.notes || []).map((text) => ["note", text]),
  ];
  list.replaceChildren(
    ...items.map(([kind, text]) => {
      const li = document.createElement("li");
      li.className = kind;
      li.dataset.kind = kind;
      const tag = document.createElement("strong");
      tag.textContent = `${t(`add.msg.${kind}`)}: `;
      li.append(tag, document.createTextNode(text));
      return li;
    }),
  );
  list.hidden = items.length === 0;
  const tips = robot.chain?.tips || [];
  const select = $("#tip-select");
  select.replaceChildren(
    ...tips.map((name) => {
      const o = document.createElement("option");
      o.value = o.textContent = name;
      return o;
    }),
  );
  if (tips.length) select.value = robot.chain.tip;
  $("#tip-row").hidden = tips.length < 2;
}

// ---- start --------------------------------------------------------------------------------------
async function main() {
  const [, notation] = await Promise.all([initI18n(), loadNotation().catch(() => null)]);
  page.notation = notation;
  bindLangButtons();
  renderEquation();
  loadExample({ ...LECTURE_EXAMPLE, name: t("add.dh.name_default") });
  bindAddForm();
  window.addEventListener("robodyn:lang", () => {
    followLang(getLang());
    renderEquation();
    renderRobots();
    renderMine();
    renderCatalog();
    renderLessons();
    numberRows();
    applyI18n();
  });
  renderMine();
  await Promise.all([loadRobots(), loadCatalog(), loadLessons(), checkMine()]);
}

main().catch((exc) => {
  console.error(exc);
  const status = $("#robots-status");
  status.hidden = false;
  status.classList.add("error-line");
  status.textContent = String(exc.message || exc);
});
