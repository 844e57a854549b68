// The HTTP API (../shared/ARCHITECTURE.md) and the robots a user added in this browser.

export class ApiError extends Error {
  constructor(status, detail) {
    super(detail);
    this.status = status;
    this.detail = detail;
  }
}

/** A readable message from a FastAPI `detail`: a string, or pydantic's list of {loc, msg}. */
export function formatDetail(detail) {
  if (detail == null) return "";
  if (typeof detail === "string") return detail;
  if (Array.isArray(detail)) {
    return detail
      .map((e) => {
        if (typeof e === "string") return e;
        const loc = Array.isArray(e.loc) ? e.loc.filter((x) => x !== "body").join(".") : "";
        return loc ? `${loc}: ${e.msg}` : e.msg ?? JSON.stringify(e);
      })
      .join("; ");
  }
  return typeof detail === "object" ? JSON.stringify(detail) : String(detail);
}

/** fetch + JSON; throws ApiError(status, readable detail) on 4xx/5xx and ApiError(0, …) offline. */
export async function api(path, { method = "GET", body, signal } = {}) {
  let res;
  try {
    res = await fetch(path, {
      method,
      signal,
      headers: body === undefined ? {} : { "Content-Type": "application/json" },
      body: body === undefined ? undefined : JSON.stringify(body),
    });
  } catch (exc) {
    if (exc.name === "AbortError") throw exc;
    throw new ApiError(0, exc.message || "network error");
  }
  let data = null;
  const text = await res.text();
  if (text) {
    try {
      data = JSON.parse(text);
    } catch {
      data = { detail: text.slice(0, 300) };
    }
  }
  if (!res.ok) throw new ApiError(res.status, formatDetail(data?.detail) || `HTTP ${res.status}`);
  return data;
}

// ---- robots added by the user -------------------------------------------------------------------
// localStorage["robodyn.userRobots"] = [{id, name, dof, joints, definition: {urdf}|{dh}|null, added}]
// The server keeps user robots in its data folder under an id derived from their definition, so a link
// works after a restart. Should a server not know one (another data folder), the stored definition is
// sent again as a fallback; the same definition gives the same id, so nothing is duplicated. A robot
// uploaded as a package (zip or folder) is not stored here (definition null): its download is the file.

const USER_KEY = "robodyn.userRobots";

export function loadUserRobots() {
  try {
    const list = JSON.parse(localStorage.getItem(USER_KEY) || "[]");
    return Array.isArray(list) ? list.filter((r) => r && r.id && (r.definition || r.package)) : [];
  } catch {
    return [];
  }
}

function saveUserRobots(list) {
  try {
    localStorage.setItem(USER_KEY, JSON.stringify(list));
  } catch {
    /* quota or storage disabled: the robot still works until the page is closed */
  }
}

export function findUserRobot(id) {
  return loadUserRobots().find((r) => r.id === id || (r.previousIds || []).includes(id)) || null;
}

function remember(robot, definition) {
  const entry = {
    id: robot.id,
    name: robot.name,
    dof: robot.dof,
    joints: robot.joints,
    definition: definition ?? null,
    package: !definition,
    added: new Date().toISOString(),
  };
  saveUserRobots([entry, ...loadUserRobots().filter((r) => r.id !== entry.id)]);
  return entry;
}

/** POST /api/robots and remember the robot; returns {entry, robot} (robot: the server's reply with
 * notes, warnings and the chain). */
export async function addUserRobot(definition) {
  const robot = await api("/api/robots", { method: "POST", body: definition });
  return { entry: remember(robot, definition), robot };
}

/**
 * Upload a description package: `files` = [{file, path}] (a .zip, a downloaded robot, or a folder's
 * files with their paths in the folder) as multipart/form-data; `tip`: the chain's tip link.
 * Returns {entry, robot} like addUserRobot.
 */
export async function uploadUserRobot(files, { tip } = {}) {
  const form = new FormData();
  for (const { file, path } of files) form.append("file", file, path || file.name);
  if (tip) form.append("tip", tip);
  let res;
  try {
    res = await fetch("/api/robots", { method: "POST", body: form });
  } catch (exc) {
    throw new ApiError(0, exc.message || "network error");
  }
  const text = await res.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = { detail: text.slice(0, 300) };
  }
  if (!res.ok) throw new ApiError(res.status, formatDetail(data?.detail) || `HTTP ${res.status}`);
  return { entry: remember(data, null), robot: data };
}

/** The URL of a user robot's one-file download (a zip with URDF and meshes, or its DH table). */
export function downloadUrl(id) {
  return `/api/robots/${encodeURIComponent(id)}/download`;
}

export function removeUserRobot(id) {
  saveUserRobots(loadUserRobots().filter((r) => r.id !== id));
}

/** Send a stored definition again (the server forgot it); the entry keeps its old ids as aliases. */
async function repost(entry) {
  const robot = await api("/api/robots", { method: "POST", body: entry.definition });
  const updated = {
    ...entry,
    id: robot.id,
    name: robot.name,
    dof: robot.dof,
    joints: robot.joints,
    previousIds: [...new Set([...(entry.previousIds || []), entry.id])].slice(-10),
  };
  saveUserRobots(loadUserRobots().map((r) => (r.id === entry.id ? updated : r)));
  return updated;
}

/**
 * The server's record of robot `id` (GET /api/robots/{id}). For a robot of this browser that the
 * server no longer knows, the definition is re-sent transparently. Returns {robot, id, reposted}.
 */
export async function ensureRobot(id) {
  try {
    return { robot: await api(`/api/robots/${encodeURIComponent(id)}`), id, reposted: false };
  } catch (exc) {
    const entry = exc instanceof ApiError && exc.status === 404 ? findUserRobot(id) : null;
    if (!entry || !entry.definition) throw exc;
    if (entry.id !== id) {
      // an old alias: the entry was re-sent already, try its current id first
      try {
        return { robot: await api(`/api/robots/${encodeURIComponent(entry.id)}`), id: entry.id, reposted: true };
      } catch (exc2) {
        if (!(exc2 instanceof ApiError && exc2.status === 404)) throw exc2;
      }
    }
    const updated = await repost(entry);
    return { robot: await api(`/api/robots/${encodeURIComponent(updated.id)}`), id: updated.id, reposted: true };
  }
}
