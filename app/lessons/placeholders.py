"""``{{…}}`` placeholders in lesson text: numbers computed by :mod:`app.dynamics` at render time.

Syntax: ``{{kind:positional:key=value:key=value}}`` — fields separated by ``:``, vectors by ``,``
(entries may be expressions such as ``pi/6``). Joint and link numbers are 1-based as in the lecture.
In text a placeholder becomes a ``<span class="num" data-value="…">`` with the formatted number and
its unit; inside math it becomes LaTeX (vectors as column vectors, no unit unless ``unit=`` is given).

Kinds (state keys ``q``, ``qd``, ``qdd`` in SI, or ``qdeg`` in degrees; ``g=0`` switches gravity off,
``fr=0`` friction, ``fN``/``nN`` a tool load in frame {n}):

* ``tau:<robot>:q=…:qd=…:qdd=…[:part=total|inertial|coriolis|gravity|friction|tool][:joint=k]``
* ``M:<robot>:q=…[:row=i:col=j]`` — the mass matrix M(θ) or one entry
* ``ekin:<robot>:q=…:qd=…`` — e_kin = ½ θ̇ᵀM(θ)θ̇; ``epot:<robot>:q=…`` — e_pot = −Σ m_i ⁰gᵀ⁰u_Ci (ref. 0)
* ``ne:<robot>:q=…:qd=…:qdd=…:step=forward.vd.1[:comp=x]`` — one quantity of the Newton–Euler trace
  (the stepper's step ids: ``forward.<omega|omegad|vd|vd_c|f_c|n_c>.<i>``, ``backward.<f|n|tau>.<i>``)
* ``ne_tex:<robot>:…:step=…[:which=numbers]`` — that step's equation (LaTeX; math only)
* ``lagrange:<robot>:q=…:qd=…:qdd=…:what=tau|e_kin|e_pot|M|g|n[:joint=k]`` and
  ``lagrange_tex:<robot>:what=M|e_kin|e_pot|g|n|tau[:symbolic=1]`` (math only)
* ``inertia:cuboid_corner|cuboid_center:m=…:w=…:l=…:h=…[:entry=xx|xy|…][:product=xy|xz|yz]``
* ``principal:cuboid_corner|cuboid_center:m=…:w=…:l=…:h=…[:k=1|2|3]`` — principal moments, ascending
* ``euler:m=…:w=…:l=…:h=…:omega=…[:omegad=…][:term=total|inertial|gyro|L]`` — Euler's equation
  n_C = ᶜI·ω̇ + ω × ᶜI·ω for the lecture's cuboid about its centre (``L`` = ᶜI·ω, kg·m²/s)
* ``moving:phi=…:omega=…:omegad=…:q=…:v=…:a=…:a0=…[:term=total|relative|coriolis|euler|centripetal|origin]``
  — the lecture's acceleration in a frame B turning about z_A (:func:`.kinematics.moving_frame_terms`)
* ``geom:<robot>:q=…:link=i:what=u_next|u_c|u_c_in_prev|rotated`` — for link i: ⁱ⁻¹u_i (in {i-1}),
  ⁱu_Ci (in {i}), ⁱ⁻¹u_Ci = ⁱ⁻¹u_i + ⁱ⁻¹_iR·ⁱu_Ci (in {i-1}) and ⁱ_{i-1}R·ⁱ⁻¹u_Ci (in {i}, the lecture's
  warning)
* ``ops:ne_mul|ne_add|lagrange_mul|lagrange_add|ratio_mul|ratio_add:n=…`` — the lecture's operation counts
* ``param:<robot>:what=a|d|alpha|mass|g:link=k`` — a model parameter
* ``lab:<robot>:q=…[:mode=ne:step=…]`` — a URL into the lab (for link targets)
* ``v:<name>`` — an exercise's own (randomised) value

Common options: ``digits=4``, ``unit=`` (display unit, converted), ``nounit=1``, ``comp=x|y|z``,
``abs=1``, ``neg=1``, ``row=1`` (a vector as an inline tuple instead of a column, in math).

A placeholder is parsed in :mod:`.placeholder_spec` and computed by its kind in :mod:`.placeholder_kinds`;
this module selects, converts and formats the result (and builds the lab links).

>>> render("ops:lagrange_mul:n=6", "math")
'66394'
>>> evaluate("param:lecture-2link:what=mass:link=1").unit
'kg'
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping
from urllib.parse import urlencode

import numpy as np

from . import fmt
from .placeholder_kinds import KINDS
from .placeholder_spec import COMP, PlaceholderError, Quantity, Spec, parse, parse_step, robot_of, state
from .units import FAMILIES, factor, family_of

LAB_KEYS = ("q", "qd", "qdd", "g", "fr", "fN", "nN", "parts", "units", "mode", "step")


def lab_url(
    robot,
    st: dict | None = None,
    *,
    lang: str | None = None,
    embed: bool = False,
    extra: Mapping[str, str] | None = None,
) -> str:
    """``/lab/{robot}?q=…&qd=…&qdd=…[&mode=ne&step=…][&embed=1]`` (LAB_PROTOCOL.md deep links)."""
    params: dict[str, str] = {}
    if st is not None:
        for key, name in (("q", "q"), ("qd", "qd"), ("qdd", "qdd")):
            params[name] = ",".join(_short(x) for x in np.asarray(st[key], dtype=float))
        if st.get("gravity") is not None and not np.any(st["gravity"]):
            params["g"] = "0"
        if st.get("friction") is not None and not np.any(st["friction"]):
            params["fr"] = "0"
        for key, name in (("f_N", "fN"), ("n_N", "nN")):
            if st.get(key) is not None:
                params[name] = ",".join(_short(x) for x in st[key])
    for k, v in (extra or {}).items():
        params[k] = v
    if lang:
        params["lang"] = lang
    if embed:
        params["embed"] = "1"
    return f"/lab/{robot.id}?" + urlencode(params, safe=",")


def _short(x: float) -> str:
    s = f"{float(x):.6g}"
    return "0" if s in ("-0", "0") else s


def _lab(spec: Spec, lang: str) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    extra = {k: spec.opts[k] for k in ("parts", "units", "mode", "step") if k in spec.opts}
    if "step" in extra:
        parse_step(extra["step"], robot.dof, f"{{{{{spec.source}}}}}")
    return Quantity(lab_url(robot, st, lang=lang, extra=extra), kind="url")


# --- formatting -------------------------------------------------------------------------------------------


def _select(spec: Spec, q: Quantity) -> Quantity:
    value = q.value
    if "comp" in spec.opts and isinstance(value, np.ndarray):
        c = spec.opts["comp"]
        idx = COMP.get(c)
        if idx is None:
            try:
                idx = int(c) - 1
            except ValueError:
                raise PlaceholderError(f"{{{{{spec.source}}}}}: comp= must be x, y, z or 1 … n") from None
        if not 0 <= idx < value.shape[0]:
            raise PlaceholderError(f"{{{{{spec.source}}}}}: comp={c} is out of range")
        value = float(value[idx]) if value.ndim == 1 else value[idx].copy()
    if spec.get("abs") == "1":
        value = np.abs(value) if isinstance(value, np.ndarray) else abs(value)
    if spec.get("neg") == "1":
        value = -value
    unit = q.unit
    if "unit" in spec.opts:
        target = spec.opts["unit"]
        try:
            fam_target = family_of(target)
        except KeyError:
            raise PlaceholderError(f"{{{{{spec.source}}}}}: unknown unit '{target}'") from None
        if not q.unit or family_of(q.unit) != fam_target:
            raise PlaceholderError(
                f"{{{{{spec.source}}}}}: cannot show {q.unit or 'a pure number'} in {target}"
            )
        value = value / factor(target) if isinstance(value, np.ndarray) else float(value) / factor(target)
        unit = target
    digits = int(spec.get("digits", q.digits))
    return Quantity(value, unit, q.kind, digits)


def evaluate(source: str, *, lang: str = "en", variables: Mapping[str, Quantity] | None = None) -> Quantity:
    """The quantity a placeholder stands for (after comp/abs/unit selection)."""
    spec = parse(source)
    if spec.kind == "v":
        if not spec.args or variables is None or spec.args[0] not in variables:
            raise PlaceholderError(
                f"{{{{{source}}}}}: no exercise value '{spec.args[0] if spec.args else ''}'"
            )
        return _select(spec, variables[spec.args[0]])
    if spec.kind == "lab":
        return _lab(spec, lang)
    fn = KINDS.get(spec.kind)
    if fn is None:
        raise PlaceholderError(
            f"{{{{{source}}}}}: unknown kind '{spec.kind}' (known: {', '.join(sorted([*KINDS, 'lab', 'v']))})"
        )
    try:
        return _select(spec, fn(spec))
    except PlaceholderError:
        raise
    except (ValueError, KeyError, IndexError) as exc:
        raise PlaceholderError(f"{{{{{source}}}}}: {exc}") from None


def render(
    source: str, mode: str, *, lang: str = "en", variables: Mapping[str, Quantity] | None = None
) -> str:
    """A placeholder as HTML (``mode="text"``), LaTeX (``"math"``) or a URL (``"url"``)."""
    spec = parse(source)
    q = evaluate(source, lang=lang, variables=variables)
    show_unit = spec.get("nounit") != "1"
    if q.kind == "url":
        if mode != "url":
            return f'<a href="{html.escape(str(q.value))}">{html.escape(str(q.value))}</a>'
        return str(q.value)
    if q.kind == "tex":
        if mode != "math":
            raise PlaceholderError(f"{{{{{source}}}}}: LaTeX output belongs inside $…$ or $$…$$")
        return str(q.value)
    if mode == "url":
        raise PlaceholderError(f"{{{{{source}}}}}: a number is not a link target")
    if q.kind == "int":
        text = fmt.int_text(int(q.value))
        if mode == "math":
            return str(int(q.value))
        return f'<span class="num" data-value="{int(q.value)}">{text}</span>'
    if mode == "math":
        unit = q.unit if (show_unit and "unit" in spec.opts) else ""
        return fmt.value_tex(q.value, lang, q.digits, unit, row=spec.get("row") == "1")
    unit = q.unit if show_unit else ""
    text = fmt.value_text(q.value, lang, q.digits, unit)
    data = html.escape(
        repr(float(q.value)) if np.ndim(q.value) == 0 else ",".join(repr(float(x)) for x in np.ravel(q.value))
    )
    return (
        f'<span class="num" data-value="{data}" data-unit="{html.escape(q.unit)}">{html.escape(text)}</span>'
    )


def known_units() -> set[str]:
    return {u for units in FAMILIES.values() for u in units}


def is_close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
