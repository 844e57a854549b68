// "Add your own robot" → Package: a folder or a .zip by drag and drop or a file picker. The files go to
// POST /api/robots as multipart/form-data (api.js uploadUserRobot), each named by its path in the folder.

/** Every file below a dropped directory entry, with its path ("pkg/meshes/a.stl"). */
async function walk(entry, prefix, out) {
  if (entry.isFile) {
    const file = await new Promise((resolve, reject) => entry.file(resolve, reject));
    out.push({ file, path: prefix + entry.name });
    return;
  }
  if (!entry.isDirectory) return;
  const reader = entry.createReader();
  for (;;) {
    // readEntries hands out at most ~100 entries per call: read until it returns none
    const batch = await new Promise((resolve, reject) => reader.readEntries(resolve, reject));
    if (!batch.length) break;
    for (const child of batch) await walk(child, `${prefix}${entry.name}/`, out);
  }
}

/** [{file, path}] from a drop (folders walked; a .zip or single files as they are). */
export async function filesFromDrop(dataTransfer) {
  const items = [...(dataTransfer.items || [])].filter((it) => it.kind === "file");
  const entries = items.map((it) => (it.webkitGetAsEntry ? it.webkitGetAsEntry() : null));
  if (entries.length && entries.every(Boolean)) {
    const out = [];
    for (const entry of entries) await walk(entry, "", out);
    return out;
  }
  return [...(dataTransfer.files || [])].map((file) => ({ file, path: file.name }));
}

/** [{file, path}] from an <input type=file> (a folder picker gives webkitRelativePath). */
export function filesFromInput(input) {
  return [...(input.files || [])].map((file) => ({ file, path: file.webkitRelativePath || file.name }));
}

/** "robot.zip (1.2 MB)" or "my_robot/ (14 files, 3.4 MB)". */
export function describe(files, t) {
  const bytes = files.reduce((s, f) => s + f.file.size, 0);
  const size = bytes > 1e6 ? `${(bytes / 1e6).toFixed(1)} MB` : `${(bytes / 1e3).toFixed(1)} kB`;
  if (files.length === 1) return t("add.pkg.one", { name: files[0].path, size });
  const top = files[0].path.split("/")[0];
  return t("add.pkg.many", { name: files.every((f) => f.path.startsWith(`${top}/`)) ? `${top}/` : "", n: files.length, size });
}

/**
 * Bind the drop zone and pickers; `onFiles(files)` gets [{file, path}] whenever the user chose some.
 */
export function bindPackagePanel({ zone, fileInput, folderInput, onFiles }) {
  const stop = (ev) => {
    ev.preventDefault();
    ev.stopPropagation();
  };
  for (const type of ["dragenter", "dragover"]) {
    zone.addEventListener(type, (ev) => {
      stop(ev);
      zone.classList.add("dragging");
    });
  }
  zone.addEventListener("dragleave", (ev) => {
    stop(ev);
    zone.classList.remove("dragging");
  });
  zone.addEventListener("drop", async (ev) => {
    stop(ev);
    zone.classList.remove("dragging");
    const files = await filesFromDrop(ev.dataTransfer);
    if (files.length) onFiles(files);
  });
  for (const input of [fileInput, folderInput]) {
    input.addEventListener("change", () => {
      const files = filesFromInput(input);
      if (files.length) onFiles(files);
      input.value = "";
    });
  }
}
