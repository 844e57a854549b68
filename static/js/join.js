// The course-key page (/join): POST /api/join sets the HttpOnly cookie, then on to ?next= (a path of
// this server only). A wrong key says so in both languages.

const params = new URLSearchParams(location.search);
const next = params.get("next") || "/";
const target = next.startsWith("/") && !next.startsWith("//") && !next.startsWith("/\\") ? next : "/";
const form = document.getElementById("join-form");
const input = document.getElementById("join-key");
const message = document.getElementById("join-message");

function say(state, text) {
  message.dataset.join = state;
  message.textContent = text;
}

if (params.get("wrong")) say("wrong", "Falscher Schlüssel / wrong key");

form.addEventListener("submit", async (ev) => {
  ev.preventDefault();
  say("busy", "…");
  let res;
  try {
    res = await fetch("/api/join", {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ key: input.value.trim() }),
    });
  } catch {
    say("error", "Server nicht erreichbar / server not reachable");
    return;
  }
  if (res.ok) {
    say("ok", "✓");
    location.replace(target);
    return;
  }
  let detail = "";
  try {
    detail = (await res.json()).detail || "";
  } catch {
    /* no JSON body */
  }
  say("wrong", res.status === 403 ? "Falscher Schlüssel / wrong key" : `${res.status} ${detail}`);
  input.select();
});
