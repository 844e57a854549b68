"""Lab modes Simulation and Lagrange, and the comparison page, in a real browser (Chromium +
Playwright) against the real server. Contract: docs/LAB_PROTOCOL.md ("Simulation mode"),
../shared/ARCHITECTURE.md (/lagrange, /api/opcounts).

Hooks used (see static/js/modes/*.js): [data-sim="t"|"status"|"drift"|"error"], the plots'
data-points/data-series, the panel's data-sim-ready/data-sim-pending; [data-lg-math], [data-lg],
[data-ne], [data-lg-state], [data-lg-refusal]; on /compare #cmp-table rows and [data-ratio]."""

from __future__ import annotations

import json
import math

import pytest

from .helpers import open_lab, slider

pytestmark = pytest.mark.browser

LECTURE_NE_MUL_6 = 126 * 6 - 99
LECTURE_LA_MUL_6 = 32 * 6**4 + 86 * 6**3 + 171 * 6**2 + 53 * 6 - 128


# ---- simulation -----------------------------------------------------------------------------------
def sim_ready(page, timeout: float = 15_000) -> None:
    """The sim panel is built and the reply to the newest command has arrived."""
    page.wait_for_selector("#mode-sim[data-sim-ready]:not([data-sim-pending])", timeout=timeout)


def sim_time(page) -> float:
    return float(page.locator('[data-sim="t"]').get_attribute("data-value"))


def wait_sim_time(page, t: float, timeout: float = 15_000) -> None:
    page.wait_for_function(
        "t => Number(document.querySelector('[data-sim=\"t\"]').dataset.value) >= t",
        arg=t,
        polling=50,
        timeout=timeout,
    )


def q_sliders(page, n: int) -> list[float]:
    return [float(slider(page, "q", i).input_value()) for i in range(n)]


def series_attr(page, plot: str, key: str, attr: str) -> float:
    """A number of one series' legend item (shared/plot.js: data-count, data-last, data-min, …)."""
    return float(page.locator(f'[data-plot="{plot}"] .tplot-item[data-series="{key}"]').get_attribute(attr))


def chart_points(page, plot: str) -> int:
    return int(page.locator(f'[data-plot="{plot}"] .tplot-chart').get_attribute("data-points"))


def wait_points(page, plot: str, n: int) -> None:
    """At least n samples in the plot (the server sends ~30 frames a second, fewer on a busy machine)."""
    page.wait_for_function(
        "([p, n]) => Number(document.querySelector(`[data-plot='${p}'] .tplot-chart`).dataset.points) >= n",
        arg=[plot, n],
        polling=50,
        timeout=10_000,
    )


def sim_actions(page) -> list[dict]:
    """Record the sim messages the page sends on its websocket (read the list later)."""
    sent: list[dict] = []

    def on_ws(ws):
        def on_frame(payload):
            try:
                msg = json.loads(payload)
            except (TypeError, ValueError):
                return
            if isinstance(msg, dict) and msg.get("type") == "sim":
                sent.append(msg)

        ws.on("framesent", on_frame)

    page.on("websocket", on_ws)
    return sent


def canvas_has_colour(page, plot: str, colour: str) -> bool:
    """uPlot drew: some pixels of the plot's canvas have the series colour (#rrggbb)."""
    return page.eval_on_selector(
        f'[data-plot="{plot}"] canvas',
        """(c, hex) => {
          const [r, g, b] = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
          const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
          let hits = 0;
          for (let k = 0; k < d.length; k += 4) {
            const dist = Math.abs(d[k] - r) + Math.abs(d[k + 1] - g) + Math.abs(d[k + 2] - b);
            if (dist < 40 && d[k + 3] > 200) hits++;
          }
          return hits > 30;
        }""",
        colour,
    )


def test_sim_pendulum_zero_torque_conserves_energy(page, shot):
    sent = sim_actions(page)
    open_lab(page, "/lab/pendulum?mode=sim&q=0&qd=0&fr=0")
    sim_ready(page)
    assert page.locator('[data-sim-setting="source"]').input_value() == "zero"
    assert not page.locator('[data-sim-setting="friction_on"]').is_checked(), "fr=0 of the link"
    assert page.locator('[data-sim="status"]').get_attribute("data-status") == "ready"
    # the page offers dt ≥ 0.5 ms and speed ≤ 2×, all within the limits the server sent with the session
    limits = page.evaluate("window.robodynLab.session.limits")
    dts = [
        float(x)
        for x in page.eval_on_selector_all('[data-sim-setting="dt"] option', "os => os.map(o => o.value)")
    ]
    speeds = [
        float(x)
        for x in page.eval_on_selector_all('[data-sim-setting="speed"] option', "os => os.map(o => o.value)")
    ]
    assert min(dts) == 0.0005 and max(speeds) == 2
    assert all(limits["dt_min"] <= v <= limits["dt_max"] for v in dts), (dts, limits)
    assert all(limits["speed_min"] <= v <= limits["speed_max"] for v in speeds), (speeds, limits)
    page.select_option('[data-sim-setting="speed"]', "2")  # simulated time runs at 2× wall time
    page.click('[data-sim-action="play"]')
    wait_sim_time(page, 1.6)
    assert page.locator('[data-sim="status"]').get_attribute("data-status") == "playing"

    # the three plots show data (~30 frames a second; fewer when the machine is busy)
    for plot in ("q", "tau", "energy"):
        wait_points(page, plot, 15)
    page.wait_for_function(
        '() => Number(document.querySelector(\'[data-plot="energy"] [data-series="total"]\')'
        "?.dataset.count) >= 15",
        polling=50,
        timeout=5_000,
    )
    for key in ("kinetic", "potential", "total", "friction_loss", "work_in"):
        assert series_attr(page, "energy", key, "data-count") >= 15, key
    for key in ("applied", "inertial", "coriolis", "gravity", "friction"):
        assert series_attr(page, "tau", key, "data-count") >= 15, key
    # the part colours of static/notation.json, on the legend and on uPlot's canvas
    notation = json.loads(page.evaluate("fetch('/static/notation.json').then(r => r.text())"))
    colours = {p["key"]: p["colour"] for p in notation["parts"]}
    for key in ("inertial", "coriolis", "gravity", "friction"):
        item = page.locator(f'[data-plot="tau"] .tplot-item[data-series="{key}"]')
        assert item.get_attribute("data-color") == colours[key], key
    assert canvas_has_colour(page, "tau", colours["gravity"]), "uPlot drew the gravity part"
    assert canvas_has_colour(page, "q", "#0f5e63"), "uPlot drew q₁(t)"

    # the pendulum swings (from the horizontal down through −90° towards −180° and back): q spans
    # most of a half turn, and the slider shows the simulation's newest value
    span = series_attr(page, "q", "q0", "data-max") - series_attr(page, "q", "q0", "data-min")
    assert span > 90, f"q(t) swings ({span}°)"
    last_q = series_attr(page, "q", "q0", "data-last")
    assert -181 < last_q < 1, "degrees, between the two horizontals"

    # τ = 0, no friction: the total stays flat and the page says so
    drift = page.locator('[data-sim="drift"]')
    value = float(drift.get_attribute("data-value"))
    assert 0 <= value < 1e-6, f"relative drift of the total energy {value}"
    line = page.locator(".drift-line")
    assert line.get_attribute("data-verdict") == "flat"
    assert "total energy" in line.inner_text()
    assert "must stay constant" in page.locator(".drift-note").inner_text()
    shot(page, "pendulum")

    # semi-implicit Euler at 5 ms, in the middle of the run: the settings change in place ("update":
    # no new run, the server's clock carries on) and the drift becomes visible (but stays bounded)
    n_sent = len(sent)
    points = chart_points(page, "q")
    t0 = sim_time(page)
    page.click('[data-method="semi-implicit-euler"]')
    page.select_option('[data-sim-setting="dt"]', "0.005")
    wait_sim_time(page, t0 + 1.0)
    new = sent[n_sent:]
    assert [m["action"] for m in new] == ["update", "update"], new
    assert new[0].get("method") == "semi-implicit-euler" and "q" not in new[0]
    assert new[1].get("dt") == 0.005
    assert chart_points(page, "q") > points, "the plots carried on (time never went back)"
    value_euler = float(drift.get_attribute("data-value"))
    assert value_euler > value and value_euler < 0.2

    # the page's angle unit switched to rad while running: q(t) is redrawn in rad, history included
    page.click('#units-switch [data-units="rad"]')
    page.wait_for_function(
        '() => Number(document.querySelector(\'[data-plot="q"] [data-series="q0"]\').dataset.min) > -3.3',
        polling=50,
        timeout=5_000,
    )
    assert -math.pi - 0.01 < series_attr(page, "q", "q0", "data-min") < -1.5, "the swing, in rad"
    page.click('#units-switch [data-units="deg"]')
    page.wait_for_function(
        '() => Number(document.querySelector(\'[data-plot="q"] [data-series="q0"]\').dataset.min) < -90',
        polling=50,
        timeout=5_000,
    )

    # paused, the slider shows the simulation's last state (the legend's value of q₁, in degrees)
    page.click('[data-sim-action="pause"]')
    sim_ready(page)
    legend = page.locator('[data-plot="q"] [data-series="q0"] .tplot-value').inner_text()
    shown_deg = float(legend.strip("= °").replace("\u2212", "-"))
    assert math.degrees(q_sliders(page, 1)[0]) == pytest.approx(shown_deg, abs=0.06)
    assert not page.js_errors


def test_sim_gravity_compensation_floats_and_pause_stops_time(page, shot):
    q0 = [0.4, 0.6, -0.3]
    open_lab(page, "/lab/planar-3r?mode=sim&q=0.4,0.6,-0.3&qd=0,0,0")
    sim_ready(page)
    page.select_option('[data-sim-setting="source"]', "gravity")
    page.select_option('[data-sim-setting="speed"]', "2")
    assert page.locator('[data-sim-setting="friction_on"]').is_checked()
    page.click('[data-sim-action="play"]')
    wait_sim_time(page, 1.2)
    wait_points(page, "q", 10)
    # τ = g(θ) from rest: nothing moves
    for got, want in zip(q_sliders(page, 3), q0, strict=True):
        assert abs(got - want) < 1e-7
    assert series_attr(page, "tau", "applied", "data-last") == pytest.approx(
        series_attr(page, "tau", "gravity", "data-last"), abs=1e-9
    )

    # pause: the clock stops (the reply carries the state at the pause)
    page.click('[data-sim-action="pause"]')
    sim_ready(page)
    assert page.locator('[data-sim="status"]').get_attribute("data-status") == "paused"
    t_paused = sim_time(page)
    page.wait_for_timeout(700)
    assert sim_time(page) == t_paused
    assert page.locator('[data-sim-action="play"]').is_enabled()
    shot(page, "gravity-paused")

    # reset: back to t = 0 at the start state
    page.click('[data-sim-action="reset"]')
    sim_ready(page)
    assert sim_time(page) == 0
    assert q_sliders(page, 3) == pytest.approx(q0, abs=1e-12)

    # errors of the simulation are shown in the panel
    page.evaluate("window.robodynLab.send({type: 'sim', action: 'jump'})")
    err = page.locator('[data-sim="error"]')
    err.wait_for(state="visible")
    assert "action must be" in err.inner_text()
    assert page.locator('[data-sim="status"]').get_attribute("data-status") == "error"
    assert not page.js_errors


def test_sim_new_source_mid_run_keeps_clock_and_energies(page, shot):
    """Gravity compensation switched on while the arm falls (friction on): an update, the run carries
    on — time, the friction loss and the work go on from where they were, so the balance
    e_kin + e_pot + E_R − W stays flat across the change (a reset of E_R or W would jump by joules)."""
    sent = sim_actions(page)
    open_lab(page, "/lab/planar-3r?mode=sim&q=0.4,0.6,-0.3&qd=0,0,0")
    sim_ready(page)
    page.select_option('[data-sim-setting="speed"]', "2")
    page.click('[data-sim-action="play"]')
    wait_sim_time(page, 1.0)
    loss_before = series_attr(page, "energy", "friction_loss", "data-last")
    assert loss_before > 0.5, "friction took energy out while the arm fell"
    t_before = sim_time(page)
    n_sent = len(sent)
    page.select_option('[data-sim-setting="source"]', "gravity")
    wait_sim_time(page, t_before + 0.8)
    new = sent[n_sent:]
    assert [m["action"] for m in new] == ["update"], new
    assert new[0]["source"]["kind"] == "gravity" and "q" not in new[0] and "qd" not in new[0]
    assert page.locator('[data-sim="status"]').get_attribute("data-status") == "playing"
    assert series_attr(page, "energy", "friction_loss", "data-last") > loss_before
    assert series_attr(page, "energy", "friction_loss", "data-min") == pytest.approx(0, abs=1e-9), (
        "the plot still shows the run from t = 0"
    )
    assert abs(series_attr(page, "energy", "work_in", "data-last")) > 0.5, "τ = g(θ) does work on the arm"
    drift = float(page.locator('[data-sim="drift"]').get_attribute("data-value"))
    assert drift < 1e-6, f"the balance across the update drifted by {drift}"
    shot(page, "gravity-mid-run")
    assert not page.js_errors


def test_sim_constant_torques_from_gravity_hold_and_bad_gains_are_shown(page):
    """τ_const = g(θ) now (the button) holds the pose; a gain that is not a number is named in the
    panel, is not sent, and Play waits for a valid value."""
    sent = sim_actions(page)
    q0 = [0.4, 0.6, -0.3]
    open_lab(page, "/lab/planar-3r?mode=sim&q=0.4,0.6,-0.3&qd=0,0,0")
    sim_ready(page)
    page.select_option('[data-sim-setting="source"]', "constant")
    page.locator(".sim-const").wait_for(state="visible")
    page.click('[data-sim-action="from-g"]')
    fields = [float(page.locator(f'[data-sim-tau-field="{i}"]').input_value()) for i in range(3)]
    assert any(abs(v) > 1 for v in fields), fields
    page.select_option('[data-sim-setting="speed"]', "2")
    page.click('[data-sim-action="play"]')
    wait_sim_time(page, 1.0)
    for got, want in zip(q_sliders(page, 3), q0, strict=True):
        assert abs(got - want) < 1e-7, "g(θ) at the start pose holds it"
    constant = [m for m in sent if m.get("source", {}).get("kind") == "constant"]
    assert constant, "the torques went to the server as an update"
    tau_sent = constant[-1]["source"]["params"]["tau"][0]
    assert tau_sent == pytest.approx(series_attr(page, "tau", "gravity", "data-last"), abs=1e-9)
    assert series_attr(page, "tau", "applied", "data-last") == pytest.approx(tau_sent, abs=1e-12)

    page.click('[data-sim-action="pause"]')
    sim_ready(page)
    page.select_option('[data-sim-setting="source"]', "pd")
    n_sent = len(sent)
    page.fill('[data-sim-setting="kp"]', "fast")
    alert = page.locator('[data-sim="invalid"]')
    alert.wait_for(state="visible")
    assert "K_p" in alert.inner_text() and "fast" in alert.inner_text()
    page.click('[data-sim-action="play"]')
    page.wait_for_timeout(400)
    assert page.locator('[data-sim="status"]').get_attribute("data-status") == "paused"
    assert not [m for m in sent[n_sent:] if m["action"] == "start"], "no start with a bad gain"
    page.fill('[data-sim-setting="kp"]', "20")
    assert alert.is_hidden()
    page.click('[data-sim-action="play"]')
    page.wait_for_function(
        "() => document.querySelector('[data-sim=\"status\"]').dataset.status === 'playing'", timeout=5_000
    )
    pd = [m for m in sent[n_sent:] if m.get("source", {}).get("kind") == "pd"]
    assert pd and pd[-1]["source"]["params"]["kp"] == 20
    assert not page.js_errors


# ---- Lagrange -------------------------------------------------------------------------------------
MATH_KEYS = ("e_kin", "e_pot", "M", "n", "g", "tau")


def wait_math(page, timeout: float = 30_000) -> None:
    page.wait_for_selector('[data-lg-math="tau"] .katex', timeout=timeout)


def evaluate_and_check(page, api, robot_id: str) -> dict:
    """Click "evaluate"; Lagrange's τ must equal /dynamics' τ − friction at the state shown."""
    page.click('[data-lg-action="evaluate"]')
    page.wait_for_selector("[data-lg-eval]:not([hidden]) [data-lg-state]")
    state = json.loads(page.locator("[data-lg-state]").get_attribute("data-lg-state"))
    status, ne = api("POST", f"/api/robots/{robot_id}/dynamics", state)
    assert status == 200, ne
    n = len(state["q"])
    for i in range(n):
        lg_tau = float(page.locator(f'[data-lg="tau"][data-joint="{i}"]').get_attribute("data-value"))
        want = ne["tau"][i] - ne["friction"][i]
        assert abs(lg_tau - want) <= 1e-9 * max(1.0, abs(want)), (i, lg_tau, want)
        shown_ne = float(page.locator(f'[data-ne="tau"][data-joint="{i}"]').get_attribute("data-value"))
        assert shown_ne == pytest.approx(ne["tau"][i], rel=1e-12, abs=1e-12)
        for key, api_key in (("n", "coriolis"), ("g", "gravity")):
            v = float(page.locator(f'[data-lg="{key}"][data-joint="{i}"]').get_attribute("data-value"))
            assert abs(v - ne[api_key][i]) <= 1e-9 * max(1.0, abs(ne[api_key][i])), (key, i)
        for j in range(n):
            m = float(
                page.locator(f'[data-lg="M"][data-joint="{i}"][data-col="{j}"]').get_attribute("data-value")
            )
            assert abs(m - ne["mass_matrix"][i][j]) <= 1e-9 * max(1.0, abs(ne["mass_matrix"][i][j]))
    assert page.locator("[data-lg-max-diff]").get_attribute("data-agree") == "true"
    return ne


def test_lagrange_lecture_2link_renders_and_matches_newton_euler(page, api, shot):
    open_lab(page, "/lab/lecture-2link?mode=lagrange&q=0.3,-0.7&qd=0.5,-1&qdd=2,1.25")
    wait_math(page)
    for key in (*MATH_KEYS, "e_kin_lin_1", "e_kin_rot_1", "e_kin_lin_2", "e_kin_rot_2", "e_pot_1", "e_pot_2"):
        assert page.locator(f'[data-lg-math="{key}"] .katex').count() == 1, key
    assert page.locator("#mode-lagrange .katex-error").count() == 0
    # no raw TeX on the page: KaTeX rendered everything (its HTML output has no TeX source in it)
    texts = page.eval_on_selector_all("#mode-lagrange .lg-math", "els => els.map(e => e.innerText)")
    assert texts and not any("\\" in x for x in texts), [x for x in texts if "\\" in x][:1]
    # a "copy LaTeX" button per expression, with the server's LaTeX
    status, body = api(
        "POST", "/api/robots/lecture-2link/lagrange", {"q": [0.3, -0.7], "qd": [0.5, -1], "qdd": [2, 1.25]}
    )
    assert status == 200
    assert page.locator("[data-lg-copy]").count() == page.locator("[data-lg-math]").count()
    assert (
        page.locator('[data-lg-copy="M"]').get_attribute("data-latex")
        == "M(\\vec{\\theta}) = " + body["latex"]["M"]
    )
    page.context.grant_permissions(["clipboard-read", "clipboard-write"])
    page.click('[data-lg-copy="g"]')
    page.locator("#toast").wait_for(state="visible")
    assert page.evaluate("navigator.clipboard.readText()") == "g(\\vec{\\theta}) = " + body["latex"]["g"]
    # the footnote on the slide's stray Q, the friction note, the link to the comparison
    assert "stray" in page.locator('[data-lg-note="q"]').inner_text()
    assert page.locator('[data-lg-action="compare"]').get_attribute("href").startswith("/compare?")

    ne = evaluate_and_check(page, api, "lecture-2link")
    assert ne["friction"] == [0.0, 0.0]  # this arm has no friction; planar-3r below has
    shot(page, "lecture-2link")

    # German: the lecture's terms; math stays rendered
    page.click('[data-lang-button="de"]')
    page.wait_for_function("() => document.documentElement.lang === 'de'")
    heads = page.eval_on_selector_all("[data-lg-section] > h3", "els => els.map(e => e.textContent)")
    assert "Massenträgheitsmatrix M(θ)" in heads
    assert "Zentrifugal- und Corioliskomponenten n(θ, θ̇)" in heads
    assert "Gravitationskomponenten g(θ)" in heads
    assert "Kinetische Energie" in heads and "Potentielle Energie" in heads
    assert "das inverse dynamische Problem" in " ".join(heads)
    assert "Linearer Anteil" in page.locator('[data-lg-section="ekin"]').inner_text()
    assert "Vektor τ" in page.locator('[data-lg-note="q"]').inner_text()
    assert page.locator("#mode-lagrange .katex-error").count() == 0
    assert page.locator("[data-lg-eval] h3").inner_text().startswith("Im aktuellen Zustand")
    shot(page, "lecture-2link-de")
    assert not page.js_errors


def test_lagrange_planar_3r_friction_is_not_in_lagrange(page, api):
    open_lab(page, "/lab/planar-3r?mode=lagrange&q=0.2,0.9,-0.4&qd=0.7,-0.5,1.1&qdd=0.3,-1,2")
    wait_math(page)
    ne = evaluate_and_check(page, api, "planar-3r")
    assert any(abs(f) > 1e-3 for f in ne["friction"]), "friction matters here"
    # the numbers follow the sliders after the first evaluation
    before = page.locator('[data-lg="tau"][data-joint="0"]').get_attribute("data-value")
    slider(page, "qd", 0).fill("-1.5")
    page.wait_for_function(
        'v => document.querySelector(\'[data-lg="tau"][data-joint="0"]\')?.dataset.value !== v',
        arg=before,
        polling=50,
        timeout=10_000,
    )
    state = json.loads(page.locator("[data-lg-state]").get_attribute("data-lg-state"))
    assert state["qd"][0] == -1.5
    evaluate_and_check(page, api, "planar-3r")
    assert not page.js_errors


def test_lagrange_refuses_large_robots_with_a_reason(page, api, shot):
    open_lab(page, "/lab/panda?mode=lagrange")
    box = page.locator("[data-lg-refusal]")
    box.wait_for(state="visible", timeout=15_000)
    sent = page.evaluate("window.__robodyn.lastSent")
    status, body = api(
        "POST", "/api/robots/panda/lagrange", {"q": sent["q"], "qd": sent["qd"], "qdd": sent["qdd"]}
    )
    assert 400 <= status < 500
    text = box.inner_text()
    assert body["detail"] in text, "the server's message is shown"
    assert "O(n⁴)" in text and "n = 7" in text and "URDF" in text
    # the lecture's counts for n = 7, as GET /api/opcounts sends them (no copy of the formulas here)
    page.wait_for_selector("[data-lg-refusal][data-lecture-mul]", timeout=15_000)
    status, counts = api("GET", "/api/opcounts?n_max=7")
    assert status == 200
    lec = counts[6]["lecture"]
    assert box.get_attribute("data-lecture-mul") == f"{lec['newton_euler']['mul']},{lec['lagrange']['mul']}"
    text = box.inner_text()
    assert f"{lec['lagrange']['mul']:,}".replace(",", "\u202f") in text
    assert page.locator('[data-lg-action="evaluate"]').is_hidden()
    assert page.locator("[data-lg-math]").count() == 0
    shot(page, "panda")

    # a DH robot with 4 joints: the server's "3 joints" reason, in German on the German page
    open_lab(page, "/lab/scara?mode=lagrange&lang=de")
    box.wait_for(state="visible", timeout=15_000)
    text = box.inner_text()
    assert "3 Gelenke" in text and "O(n⁴)" in text and "drei Gelenken" in text
    assert not page.js_errors


# ---- comparison page -------------------------------------------------------------------------------
def test_compare_page_table_plot_and_ratio(page, api, shot):
    page.goto("/compare?from=%2Flab%2Flecture-2link%3Fmode%3Dlagrange")
    page.wait_for_selector("body[data-ready]", timeout=40_000)
    rows = page.locator("#cmp-table tbody tr[data-n]")
    assert rows.count() == 12
    assert [
        int(x) for x in page.eval_on_selector_all("#cmp-table tbody tr", "els => els.map(e => e.dataset.n)")
    ] == list(range(1, 13))
    status, counts = api("GET", "/api/opcounts?n_max=12")
    assert status == 200
    r6 = counts[5]
    row6 = page.locator('#cmp-table tbody tr[data-n="6"]')
    assert float(row6.locator('[data-col="ne-mul"]').get_attribute("data-value")) == r6["newton_euler"]["mul"]
    assert float(row6.locator('[data-col="la-mul"]').get_attribute("data-value")) == r6["lagrange"]["mul"]
    assert float(row6.locator('[data-col="lecture-ne-mul"]').get_attribute("data-value")) == LECTURE_NE_MUL_6
    assert float(row6.locator('[data-col="lecture-la-mul"]').get_attribute("data-value")) == LECTURE_LA_MUL_6
    # the ratio at n = 6: the lecture's ≈ 100×
    lecture = float(page.locator('[data-ratio="lecture-mul"][data-n="6"]').get_attribute("data-value"))
    assert lecture == pytest.approx(LECTURE_LA_MUL_6 / LECTURE_NE_MUL_6)
    assert 90 < lecture < 110
    assert "101×" in page.locator('[data-ratio="lecture-mul"]').inner_text()
    app = float(page.locator('[data-ratio="app-mul"][data-n="6"]').get_attribute("data-value"))
    assert app == pytest.approx(r6["lagrange"]["mul"] / r6["newton_euler"]["mul"])
    assert "100×" in page.locator("#cmp-ratio").inner_text()
    # the log plot (uPlot): counted points with markers and the lecture's curves, all 12 n
    for key in ("ne", "la", "ne_lecture", "la_lecture"):
        item = page.locator(f'#cmp-plot .tplot-item[data-series="{key}"]')
        assert int(item.get_attribute("data-count")) == 12, key
        assert int(item.get_attribute("data-markers")) == (12 if key in ("ne", "la") else 0), key
    la_lecture = page.locator('#cmp-plot .tplot-item[data-series="la_lecture"]')
    assert float(la_lecture.get_attribute("data-last")) == counts[11]["lecture"]["lagrange"]["mul"]
    assert page.locator("#cmp-plot canvas").count() >= 1
    # hovering shows the values at an n in the legend
    page.locator("#cmp-plot .u-over").hover()  # scrolled into view, the cursor in the middle
    page.wait_for_function(
        "() => document.querySelector('#cmp-plot [data-series=\"ne\"] .tplot-value')"
        ".textContent.includes('n =')"
    )
    assert (
        "O(n)" in page.locator("#cmp-methods").inner_text()
        and "O(n⁴)" in page.locator("#cmp-methods").inner_text()
    )
    methods = page.locator("#cmp-methods").inner_text()
    # the lecture's counts at n = 6 as the API sends them (no formulas typed into the page)
    assert f"{r6['lecture']['newton_euler']['mul']} multiplications" in methods
    assert f"{r6['lecture']['lagrange']['mul']:,}".replace(",", "\u202f") in methods
    assert "126n" not in page.locator("#cmp-plot").inner_text(), "the legend names no formula"
    assert page.locator("#cmp-equation .katex").count() == 1
    assert page.locator("#back-to-lab").get_attribute("href") == "/lab/lecture-2link?mode=lagrange"
    shot(page, "compare", full_page=True)
    page.click('#cmp-op-switch [data-op="add"]')
    assert page.locator('#cmp-op-switch [data-op="add"]').get_attribute("aria-pressed") == "true"
    page.click('[data-lang-button="de"]')
    page.wait_for_function("() => document.documentElement.lang === 'de'")
    assert "Multiplikationen" in page.locator("#cmp-ratio").inner_text()
    assert "Lagrange (Vorlesung)" in page.locator("#cmp-table thead").inner_text()
    assert page.locator("#cmp-table tbody tr[data-n]").count() == 12
    shot(page, "compare-de")
    assert not page.js_errors


def test_compare_ignores_foreign_back_links(page):
    page.goto("/compare?from=https%3A%2F%2Fexample.org%2F")
    page.wait_for_selector("body[data-ready]", timeout=40_000)
    assert page.locator("#back-to-lab").is_hidden()
