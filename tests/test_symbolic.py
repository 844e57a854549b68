"""Symbolic answers (app.lessons.symbolic): every correct form accepted, the typical mistakes refused with
their targeted message, per-term feedback, hostile input refused quickly, references checked against
the dynamics; and the new by-hand exercises of lessons 6–9 against the Newton–Euler trace."""

from __future__ import annotations

import re
import time
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.counting import Counted, Tally
from app.dynamics.decomposition import decompose
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler
from app.lessons import content, exercises
from app.lessons.generators import by_hand
from app.lessons.symbolic import check as symbolic
from app.lessons.symbolic.names import symbol
from app.lessons.symbolic.parser import MAX_CHARS, parse
from app.lessons.units import AnswerError

NAMES = ("theta1", "theta2", "dtheta1", "dtheta2", "ddtheta1", "ddtheta2", "m1", "m2", "a1", "a2", "g")


def _inst(lesson: str, exercise: str, **params):
    spec = content.get_lesson(lesson).exercise(exercise)
    if params:
        spec = type(spec)(**{**spec.__dict__, "params": {**spec.params, **params}})
    return exercises.make_instance(spec, "4711")


def _check(inst, text: str, lang: str = "en", key: str = "answer"):
    answer = {f.key: {"value": symbolic.plain(f.reference)} for f in inst.fields}
    answer[key] = {"value": text}
    return exercises.check(inst, answer, attempts=1, give_up=False, lang=lang)


def _accepts(inst, forms, key="answer"):
    for text in forms:
        r = _check(inst, text, key=key)
        assert r["correct"], (text, r["message"])


def _refuses(inst, text, *needles, lang="en", key="answer"):
    r = _check(inst, text, lang=lang, key=key)
    assert not r["correct"] and r["status"] == "wrong", (text, r)
    msg = r["fields"][key]["message"]
    for n in needles:
        assert n in msg, (text, msg)
    return msg


# --- every equivalent form is accepted ----------------------------------------------------------------------


def test_mass_matrix_entries_in_every_form():
    m11 = _inst("lagrange", "mass-matrix-formula", entry="11")
    _accepts(
        m11,
        [
            "m1 a1^2/4 + m2 (a1^2 + a1 a2 cos θ2 + a2^2/4)",
            "m1*a1**2/4 + m2*a1**2 + m2*a1*a2*cos(theta2) + m2*a2**2/4",
            "1/4 m1 a1² + m2 a1² + m2 a1 a2 c2 + 1/4 m2 a2²",
            "m1 (a1/2)^2 + m2 ((a1 + a2/2 c2)^2 + (a2/2 s2)^2)",  # |u_C2|² from its components
            "m1*a1^2/4 + m2*(a1^2 + a1*a2*(cos(th2/2)^2 - sin(th2/2)^2) + a2^2/4)",  # half angles: numeric
            "0.25*m1*a1^2 + m2*(a1^2 + a1*a2*cos(q2) + 0,25*a2^2)",
            r"m_1 a_1^2/4 + m_2 (a_1^2 + a_1 a_2 \cos\theta_{2} + a_2^2/4)",
        ],
    )
    m12 = _inst("lagrange", "mass-matrix-formula", entry="12")
    _accepts(
        m12,
        [
            "m2 (a1 a2 cos θ₂ / 2 + a2^2/4)",
            "a2*m2*(a1*cos(theta2)/2 + a2/4)",
            "m2 a2/4 (2 a1 c2 + a2)",
            "m2*a2^2/4 + m2*a1*a2*cos(-theta2)/2",
            "m2 a2^2/4 + m2 a1 a2 sin(theta2 + pi/2)/2",
            "m2a2^2/4 + m2a1a2 c2/2",
        ],
    )
    m22 = _inst("lagrange", "mass-matrix-formula", entry="22")
    _accepts(m22, ["m2 a2^2/4", "m2*(a2/2)**2", "1/4*a2*a2*m2", "m2 a2^2 (sin^2 θ1 + cos^2 θ1)/4"])


def test_coriolis_gravity_tau_and_the_lagrange_step_in_every_form():
    n1 = _inst("lagrange", "coriolis-formula", joint=1)
    _accepts(
        n1,
        [
            "-m2 a1 a2 s2 (dθ1 dθ2 + dθ2^2/2)",
            "-m2*a1*a2*sin(theta2)*(2*dtheta1*dtheta2 + dtheta2^2)/2",
            "-m2 a1 a2 sin(θ2) θ̇1 θ̇2 - 1/2 m2 a1 a2 sin(θ2) θ̇2²",
            "-(1/2) m2 a1 a2 s2 qd2 (2 qd1 + qd2)",
            "-m2*a1*a2*sin(q2)*thetadot1*thetadot2 - m2*a1*a2*sin(q2)*thetadot2**2/2",
        ],
    )
    n2 = _inst("lagrange", "coriolis-formula", joint=2)
    _accepts(
        n2,
        [
            "m2 a1 a2 s2 dθ1^2 / 2",
            "1/2*m2*a1*a2*sin(theta2)*dtheta1**2",
            "m2 a1 a2 (s12 c1 - c12 s1) dq1^2/2",
        ],
    )
    g1 = _inst("lagrange", "gravity-formula", joint=1)
    _accepts(
        g1,
        [
            "g (m1 a1/2 + m2 a1) cos θ1 + m2 g a2/2 cos(θ1+θ2)",
            "(m1/2 + m2) a1 g c1 + m2 g a2 c12 / 2",
            "g*(a1*m1*cos(theta1)/2 + a1*m2*cos(theta1)"
            " + a2*m2*(cos(theta1)*cos(theta2) - sin(theta1)*sin(theta2))/2)",
        ],
    )
    g2 = _inst("lagrange", "gravity-formula", joint=2)
    _accepts(g2, ["m2 g a2/2 cos(θ1+θ2)", "m2*g*a2*(c1*c2 - s1*s2)/2", "0.5 m2 g a2 c12"])
    tau2 = _inst("two-link-example", "tau-formula", joint=2)
    _accepts(
        tau2,
        [
            "m2 a2^2/4 (θ̈1 + θ̈2) + m2 a1 a2/2 (c2 θ̈1 + s2 θ̇1^2) + m2 g a2/2 c12",
            "m2*(a1*a2*cos(theta2)/2 + a2^2/4)*ddtheta1 + m2*a2^2/4*ddtheta2"
            " + m2*a1*a2*sin(theta2)*dtheta1^2/2 + m2*g*a2*cos(theta1 + theta2)/2",
            "qdd1 (m2 a2^2/4 + m2 a1 a2 c2/2) + qdd2 m2 a2^2/4 + 1/2 m2 a1 a2 s2 qd1^2"
            " + 1/2 m2 g a2 (c1 c2 - s1 s2)",
        ],
    )
    step2 = _inst("lagrange", "lagrange-step", joint=2)
    _accepts(
        step2,
        [
            "m2 (a1 a2 c2/2 + a2^2/4) θ̈1 + m2 a2^2/4 θ̈2 - m2 a1 a2 s2 θ̇1 θ̇2 / 2",
            "m2*(a1*a2*cos(theta2)/2 + a2**2/4)*ddtheta1 + m2*a2**2*ddtheta2/4"
            " - m2*a1*a2*sin(theta2)*dtheta1*dtheta2/2",
            "a2 m2 (a1 (c2 θ̈1 - s2 θ̇1 θ̇2)/2 + a2 (θ̈1 + θ̈2)/4)",
        ],
    )


def test_base_acceleration_as_on_the_slide():
    origin = _inst("two-link-example", "vd1-formula", point="origin")
    _accepts(origin, ["s1 g - θ̇1^2 a1", "g sin(theta1) - dtheta1**2*a1", "-a1 qd1^2 + g sin q1"], key="x")
    _accepts(origin, ["c1 g + θ̈1 a1", "g*cos(th1) + a1*thdd1"], key="y")
    _accepts(origin, ["0", "0*g"], key="z")
    centre = _inst("two-link-example", "vd1-formula", point="centre")
    _accepts(centre, ["s1 g - θ̇1^2 a1/2", "g sin θ1 - 0.5 a1 dθ1²"], key="x")
    _accepts(centre, ["c1 g + θ̈1 a1 / 2"], key="y")


def test_spellings_of_the_symbols():
    t1, dt1, ddt1 = symbol("theta1"), symbol("dtheta1"), symbol("ddtheta1")
    for text in ("theta1", "θ1", "θ₁", "th1", "q1", "theta_1", r"\theta_{1}", "ϑ1"):
        assert parse(text, NAMES).expr == t1, text
    for text in ("dtheta1", "θ̇1", "θ̇₁", "dθ1", "thetadot1", "theta1dot", "qd1", "dq1", r"\dot\theta_1"):
        assert parse(text, NAMES).expr == dt1, text
    for text in ("ddtheta1", "θ̈1", "ddθ1", "thetaddot1", "qdd1", "ddq1", r"\ddot{\theta}_1"):
        assert parse(text, NAMES).expr == ddt1, text
    assert (
        parse("c12 − s1·s2", NAMES).expr == parse("cos(theta1+theta2) - sin(theta1)*sin(theta2)", NAMES).expr
    )
    assert parse("2a1m2", NAMES).expr == 2 * symbol("a1") * symbol("m2")
    assert parse("sin^2 θ1", NAMES).expr == parse("(sin(θ1))^2", NAMES).expr
    assert parse("cos 2θ2", NAMES).expr == parse("cos(2*θ2)", NAMES).expr
    assert parse("2^3^2", NAMES).expr == 512 and parse("-2^2", NAMES).expr == -4


# --- typical mistakes: targeted messages, feedback per term -------------------------------------------------


def test_typical_mistakes_get_their_message():
    m12 = _inst("lagrange", "mass-matrix-formula", entry="12")
    _refuses(m12, "m2 a2^2/4", "cos θ₂ term is missing")
    msg = _refuses(m12, "m2 a2^2/2", "M_{12}")
    assert "factor 2" in msg
    m11 = _inst("lagrange", "mass-matrix-formula", entry="11")
    _refuses(m11, "m1 a1^2 + m2 (a1^2 + 2 a1 a2 c2 + a2^2)", "middle of the links")
    n1 = _inst("lagrange", "coriolis-formula", joint=1)
    _refuses(n1, "m2 a1 a2 s2 dθ1 dθ2 - m2 a1 a2 s2 dθ2^2/2", "sign of the Coriolis term")
    _refuses(n1, "-m2 a1 a2 s2 (dθ1 dθ2/2 + dθ2^2/2)", "appears twice")
    assert "Vorzeichen des Coriolis" in _refuses(n1, "m2 a1 a2 s2 dθ1 dθ2 - m2 a1 a2 s2 dθ2^2/2", lang="de")
    g1 = _inst("lagrange", "gravity-formula", joint=1)
    _refuses(g1, "g (m1 a1/2 + m2 a1) sin θ1 + m2 g a2/2 sin(θ1+θ2)", "looks like e_pot")
    _refuses(g1, "g m1 a1/2 cos θ1 + m2 g a2/2 cos(θ1+θ2)", "hangs on joint 1")
    tau2 = _inst("two-link-example", "tau-formula", joint=2)
    _refuses(tau2, "m2 a2^2/4 (θ̈1 + θ̈2) + m2 a1 a2/2 (c2 θ̈1 + s2 θ̇1^2)", "Gravity g(θ) is missing")
    _refuses(
        tau2, "m2 a2^2/4 (θ̈1 + θ̈2) + m2 a1 a2/2 c2 θ̈1 + m2 g a2/2 c12", "Coriolis terms n(θ, θ̇) are missing"
    )
    step1 = _inst("lagrange", "lagrange-step", joint=1)
    p, ref = step1.vars["p"], step1.fields[0].reference
    assert p.kind == "tex" and ref.has(symbol("dtheta2"))
    through_rate = next(m.value for m in step1.fields[0].mistakes if m.message == "mis.sym.ddt_chain")
    _refuses(step1, symbolic.plain(through_rate), "chain rule")
    centre = _inst("two-link-example", "vd1-formula", point="centre")
    _refuses(centre, "s1 g - θ̇1^2 a1", "origin 1", key="x")
    _refuses(centre, "-s1 g - θ̇1^2 a1/2", "Sign of gravity", key="x")


def test_feedback_per_term():
    m12 = _inst("lagrange", "mass-matrix-formula", entry="12")
    m = _refuses(m12, "m2 a1 a2 c2 / 2", "lacks the constant term")
    assert "M_{12}" in m
    m = _refuses(m12, "m2 (a1 a2 c2 / 4 + a2^2/4)", r"\cos \theta_{2}", "factor ½ too much")
    m = _refuses(m12, "m2 (a1 a2 c2 / 2 - a2^2/4)", "sign of the constant term")
    m = _refuses(m12, "m2 (a1 a2 c2 / 2 + a2^2/4) + m1 s2", "does not belong", r"\sin \theta_{2}")
    m = _refuses(m12, "m1 (a1 a2 c2 / 2) + m2 a2^2/4", "coefficient of the term with")
    m = _refuses(m12, "-m2 (a1 a2 c2 / 2 + a2^2/4)", "Right except for the sign")
    g2 = _inst("lagrange", "gravity-formula", joint=2)
    de = _refuses(g2, "m2 g a2/2 cos θ1", lang="de")
    assert r"fehlt der Term mit \(\cos\left(\theta_{1}+\theta_{2}\right)\)" in de
    assert "gehört der Term mit" in de


# --- hostile input ------------------------------------------------------------------------------------------

HOSTILE = [
    ("x" * 10_000, "at most 2000 characters"),
    ("a1+" * 700 + "a1", "at most 2000 characters"),
    ("(" * 60 + "a1" + ")" * 60, "nested too deeply"),
    ("-" * 200 + "a1", "nested too deeply"),
    ("__import__('os').system('true')", "“_”"),
    ("lambda: 1", "“:”"),
    ("a1.__class__", "“.”"),
    ("m1; import os", "“;”"),
    ("9^9^9", "Exponents"),
    ("((9^9)^9)^9", "too large"),
    ("2**1000", "Exponents"),
    ("a1^a2", "Exponents"),
    ("1e999", "too large"),
    ("99999999999999999999999999", "too large"),
    ("(a1+a2+m1+m2+g+c1+c2+s1)^10", "more than 400 terms"),
    ("(a1+a2+m1+m2)*(a1+a2+m1+m2)*(a1+a2+m1+m2)*(a1+a2+m1+m2)*(a1+a2+m1+m2)", "more than 400 terms"),
    ("1/0", "Division by zero"),
    ("a1/(m1-m1)", "Division by zero"),
    ("os", "Unknown name"),
    ("sin", "needs an argument"),
    ("(a1", "closing parenthesis is missing"),
    ("a1)", "too many"),
    ("", "Please enter"),
    ("<script>alert(1)</script>", "“&lt;”"),
]


@pytest.mark.parametrize("text, needle", HOSTILE, ids=[h[0][:24] for h in HOSTILE])
def test_hostile_input_gets_a_clear_message_fast(text, needle):
    inst = _inst("lagrange", "mass-matrix-formula", entry="12")
    t0 = time.perf_counter()
    r = _check(inst, text)
    elapsed = time.perf_counter() - t0
    assert r["status"] == "invalid" and needle in r["message"], (text[:40], r["message"])
    assert elapsed < 0.1, f"{text[:30]!r} took {elapsed * 1000:.0f} ms"
    assert "<script>" not in r["message"]


def test_student_text_in_messages_is_escaped():
    inst = _inst("lagrange", "mass-matrix-formula", entry="12")
    r = _check(inst, "<img src=x onerror=alert(1)>")
    assert r["status"] == "invalid" and "<img" not in r["message"] and "&lt;" in r["message"]
    num = _inst("two-link-example", "tau2")
    key = num.fields[0].key
    r = exercises.check(num, {key: {"value": "<b>1</b>"}}, attempts=1, give_up=False, lang="en")
    assert r["status"] == "invalid" and "<b>" not in r["message"]


def test_the_largest_allowed_answer_is_still_checked_quickly():
    inst = _inst("two-link-example", "tau-formula", joint=1)
    big = "(a1+a2+m1+m2+g+c2)^4 - (a1+m1+a2+m2+c2+g)^4 + " + symbolic.plain(inst.fields[0].reference)
    assert len(big) < MAX_CHARS
    t0 = time.perf_counter()
    r = _check(inst, big)
    assert r["correct"] and time.perf_counter() - t0 < 2.0


def test_the_parser_never_evaluates_text():
    src = "\n".join(p.read_text() for p in Path(symbolic.__file__).parent.glob("*.py"))
    body = re.sub(r'"""(.|\n)*?"""', "", src)  # docstrings may name what is not used
    for bad in (r"\beval\s*\(", r"\bexec\s*\(", r"sympify\s*\(", r"parse_expr", r"lambdify", r"__import__"):
        assert not re.search(bad, body), bad
    with pytest.raises(AnswerError):
        parse("exec('1')", NAMES)


# --- the preview endpoint -----------------------------------------------------------------------------------


def test_preview_endpoint_returns_the_parsers_latex():
    with TestClient(create_app(Settings(viewer=False))) as c:
        r = c.post("/api/lessons/symbolic/preview", json={"text": "m2 a2² θ̈1/4", "symbols": list(NAMES)})
        assert r.status_code == 200
        latex = r.json()["latex"]
        assert r"\ddot{\theta}_{1}" in latex and "m_{2}" in latex and r"\frac" in latex
        r = c.post("/api/lessons/symbolic/preview", json={"text": "9^9^9", "symbols": ["a1"], "lang": "de"})
        assert r.status_code == 422 and "Exponenten" in r.json()["detail"]
        r = c.post("/api/lessons/symbolic/preview", json={"text": "a1 <b>", "symbols": ["a1"]})
        assert r.status_code == 422 and "“<”" in r.json()["detail"], "plain text: the page escapes it"
        r = c.post("/api/lessons/symbolic/preview", json={"text": "x", "symbols": ["os.system"]})
        assert r.status_code == 422
        r = c.post("/api/lessons/symbolic/preview", json={"text": "a" * 5000, "symbols": ["a1"]})
        assert r.status_code == 422


def test_symbolic_views_carry_the_allowed_names_and_the_grammar():
    inst = _inst("lagrange", "gravity-formula")
    view = exercises.public_view(inst, "de")
    f = view["fields"][0]
    assert view["kind"] == "symbolic" and "Schreibweisen" in f["help"]
    names = {s["name"]: s for s in f["symbols"]}
    assert "θ̇1" in names["dtheta1"]["spellings"] and names["ddtheta2"]["tex"] == r"\ddot{\theta}_{2}"
    assert "reference" not in view and symbolic.plain(inst.fields[0].reference) not in str(view)


# --- the references are the dynamics' numbers ---------------------------------------------------------------


def _values(robot, q, qd, qdd):
    v = {symbol("g"): 9.81}
    for k in range(2):
        v[symbol(f"m{k + 1}")] = robot.links[k].mass
        v[symbol(f"a{k + 1}")] = robot.dh[k]["a"]
        v[symbol(f"theta{k + 1}")] = q[k]
        v[symbol(f"dtheta{k + 1}")] = qd[k]
        v[symbol(f"ddtheta{k + 1}")] = qdd[k]
    return v


def test_symbolic_references_agree_with_newton_euler():
    robot = builtin_robot("lecture-2link")
    rng = np.random.default_rng(3)
    for _ in range(3):
        q, qd, qdd = rng.uniform(-2, 2, (3, 2))
        vals = _values(robot, q, qd, qdd)
        d = decompose(robot, q, qd, qdd)
        tr = newton_euler(robot, q, qd, qdd)
        for k in (1, 2):
            tau = _inst("two-link-example", "tau-formula", joint=k).fields[0].reference
            assert float(tau.xreplace(vals)) == pytest.approx(d.tau[k - 1], abs=1e-9)
            n = _inst("lagrange", "coriolis-formula", joint=k).fields[0].reference
            assert float(n.xreplace(vals)) == pytest.approx(d.coriolis[k - 1], abs=1e-9)
            g = _inst("lagrange", "gravity-formula", joint=k).fields[0].reference
            assert float(g.xreplace(vals)) == pytest.approx(d.gravity[k - 1], abs=1e-9)
            step = _inst("lagrange", "lagrange-step", joint=k).fields[0].reference
            # τ_k = d/dt ∂l/∂θ̇_k − ∂l/∂θ_k: the step is τ minus −∂e_kin/∂θ_k + g_k
            dkin = {1: 0.0, 2: -robot.links[1].mass * robot.dh[0]["a"] * robot.dh[1]["a"] / 2}[k]
            dkin *= np.sin(q[1]) * qd[0] * (qd[0] + qd[1])  # ∂e_kin/∂θ_2 of the two point masses
            assert float(step.xreplace(vals)) == pytest.approx(
                d.tau[k - 1] + dkin - d.gravity[k - 1], abs=1e-9
            )
        for e, (i, j) in zip(("11", "12", "22"), ((0, 0), (0, 1), (1, 1)), strict=True):
            m = _inst("lagrange", "mass-matrix-formula", entry=e).fields[0].reference
            assert float(m.xreplace(vals)) == pytest.approx(d.mass_matrix[i, j], abs=1e-9)
        for point, col in (("origin", 2), ("centre", 3)):
            inst = _inst("two-link-example", "vd1-formula", point=point)
            got = [float(f.reference.xreplace(vals)) for f in inst.fields]
            assert got == pytest.approx(tr.forward[0, col], abs=1e-9), point


# --- the by-hand exercises ----------------------------------------------------------------------------------


def test_direct_two_link_solves_the_equation_of_motion():
    inst = _inst("lagrange", "direct-two-link")
    robot = builtin_robot("lecture-2link")
    q, qd = inst.vars["q"].value, inst.vars["qd"].value
    qdd = np.asarray(inst.fields[0].reference)
    assert decompose(robot, q, qd, qdd).tau == pytest.approx(inst.vars["tau"].value, abs=1e-9)
    dt = inst.vars["dt"].value
    assert np.asarray(inst.fields[1].reference) == pytest.approx(qd + qdd * dt)
    forgot = next(m.value for m in inst.fields[0].mistakes if m.message == "mis.direct_forgot_ng")
    r = exercises.check(
        inst,
        {"qdd": {"value": [str(x) for x in forgot], "unit": "rad/s²"}, "qd_next": {"value": ["0", "0"]}},
        attempts=1,
        give_up=False,
        lang="en",
    )
    assert "Subtract n + g first" in r["fields"]["qdd"]["message"]


def test_prismatic_tau_is_the_force_along_the_axis():
    inst = _inst("newton-euler", "prismatic-tau")
    robot = builtin_robot("stanford-arm")
    q, qd, qdd = (inst.vars[k].value for k in ("q", "qd", "qdd"))
    assert inst.fields[0].reference == pytest.approx(decompose(robot, q, qd, qdd).tau[2])
    n_z = float(inst.vars["n"].value[2])
    r = exercises.check(
        inst, {"answer": {"value": repr(n_z), "unit": "N"}}, attempts=1, give_up=False, lang="en"
    )
    assert not r["correct"] and "moment" in r["message"]


def test_operation_counts_of_one_step_are_those_of_the_formula():
    robot = builtin_robot("planar-3r")
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.uniform(-1, 1, (3, 3))
    tr = newton_euler(robot, q, qd, qdd)
    st = {"q": q, "qd": qd, "qdd": qdd}
    v = by_hand.step_values(robot, st, tr, 0)
    by_hand_counts = {  # counted by hand: R·x 9/6, a × b 6/3, vector sum 3 additions
        "omega": (9, 7),
        "omegad": (11, 9),
        "vd_c": (18, 15),
        "n_c": (24, 18),
        "f": (9, 9),
    }
    expected_value = {
        "omega": tr.forward[1, 0],
        "omegad": tr.forward[1, 1],
        "vd_c": tr.forward[0, 3],
        "n_c": tr.forward[0, 5],
        "f": tr.backward[1, 0],
    }
    for step, (mul, add) in by_hand_counts.items():
        value, counts = by_hand.count_step(step, v)
        assert (counts["mul"], counts["add"]) == (mul, add), step
        assert value == pytest.approx(expected_value[step], abs=1e-12), step
    t = Tally()
    _ = Counted(1.0, t) * 2.0 + 1.0
    assert (t.mul, t.add) == (1, 1)
    seen = {
        exercises.make_instance(content.get_lesson("comparison").exercise("step-operations"), s)
        .vars["eq"]
        .value
        for s in "abcdefgh"
    }
    assert len(seen) > 2, "the seed draws the equation"


def test_term_meaning_asks_each_term():
    spec = content.get_lesson("lagrange").exercise("term-meaning")
    asked = {exercises.make_instance(spec, str(s)).correct[0] for s in range(40)}
    assert asked == {"inertial", "coriolis", "gravity", "friction"}
    inst = exercises.make_instance(spec, "x")
    assert inst.vars["term"].value in exercises.public_view(inst, "en")["prompt"]


def test_random_token_soup_only_ever_gives_a_message():
    """A seeded fuzz of the grammar: any mix of its tokens is checked or refused with a message, never an
    exception of another kind, and each answer takes well under a second."""
    import random

    inst = _inst("lagrange", "mass-matrix-formula", entry="12")
    field = inst.fields[0]
    toks = ["a1", "m2", "θ1", "c2", "s12", "dθ2", "qdd1", "g", "2", "0", "1e30", "9" * 20, "0,5", "(", ")"]
    toks += [
        "+",
        "-",
        "*",
        "/",
        "^",
        "**",
        "sin",
        "cos",
        "tan",
        "sqrt",
        "pi",
        " ",
        "^2",
        "^-1",
        "1/2",
        "\ud800",
    ]
    rng = random.Random(7)
    for _ in range(300):
        text = "".join(rng.choice(toks) for _ in range(rng.randint(1, 25)))
        t0 = time.perf_counter()
        try:
            symbolic.check_field(field, text, "de")
            symbolic.preview(text, NAMES)
        except AnswerError as exc:
            assert exc.key.startswith(("sym.", "answer.")), exc.key
        assert time.perf_counter() - t0 < 1.0, text
