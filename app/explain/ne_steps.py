"""The Newton–Euler trace explained equation by equation, for the stepper and for exercise sheets.

For each forward step (link i = 1 … n) six equations — ⁱω_i, ⁱω̇_i, ⁱv̇_i, ⁱv̇_Ci, ⁱf_Ci, ⁱn_Ci — and
for each backward step (i = n-1 … 0) three — ⁱf_i, ⁱn_i, τ_{i+1}. Every equation record carries the
lecture's equation (LaTeX, with this step's indices), the same equation with the numbers substituted,
the inputs and the result with frame and unit, and where to draw the vector in the root ("world")
frame: at the frame origin for ω, ω̇, v̇, f, n; at the centre of mass for v̇_C, f_C, n_C.

The numbers are read from :class:`~app.dynamics.newton_euler.Trace`; nothing is recomputed here except
the intermediate sums the slides write inside the brackets (e.g. ⁱ⁻¹ω_i = ⁱ⁻¹ω_{i-1} + θ̇_i e_z).
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from app.dynamics.chain import Robot, frame_poses
from app.dynamics.newton_euler import UNITS, Trace, base_acceleration

SLIDE_NOTES = {
    "backward.n": {
        "de": "Auf der Folie „Momentenausgleich“ fehlt am Ende der Faktor ⁱ⁺¹f_{i+1}: "
              "der letzte Term ist ⁱu_{i+1} × ⁱ_{i+1}R · ⁱ⁺¹f_{i+1}.",
        "en": "The slide \u201cMomentenausgleich\u201d stops before the last factor: the last term is "
              "ⁱu_{i+1} × ⁱ_{i+1}R · ⁱ⁺¹f_{i+1}.",
    },
    "forward.vd": {
        "de": "Die Folie schreibt ⁱω_{i+1}, ⁱω̇_{i+1}: das sind Winkelgeschwindigkeit und -beschleunigung "
              "von Glied i+1, ausgedrückt in {i}.",
        "en": "The slide writes ⁱω_{i+1}, ⁱω̇_{i+1}: the angular velocity and acceleration of link i+1, "
              "expressed in frame {i}.",
    },
}
SIMPLIFICATIONS = {
    ("omegad", "prismatic"): {
        "latex": r"{}^{i+1}\dot{\vec\omega}_{i+1} = {}^{i+1}_{i}R\,{}^{i}\dot{\vec\omega}_{i}",
        "de": "Vereinfachung für ein Schubgelenk: die Drehung wird nur umgerechnet.",
        "en": "Simplification for a prismatic joint: the rotation is only re-expressed.",
    },
    ("vd", "revolute"): {
        "latex": r"\ddot d_{i+1}\,{}^{i}\vec e_{z_i} = 2\,{}^{i}\vec\omega_{i+1}\times\dot d_{i+1}"
                 r"\,{}^{i}\vec e_{z_i} = \vec 0",
        "de": "Vereinfachung für ein Rotationsgelenk: die Terme mit ḋ und d̈ entfallen.",
        "en": "Simplification for a revolute joint: the terms with ḋ and d̈ vanish.",
    },
}


# --- LaTeX helpers ---------------------------------------------------------------------------------


def fmt(x: float) -> str:
    """A number for display: 4 significant digits, no '-0'."""
    if abs(x) < 5e-13:
        return "0"
    s = f"{x:.4g}"
    if "e" in s:
        m, e = s.split("e")
        return rf"{m}\cdot 10^{{{int(e)}}}"
    return s


def coef(x: float) -> str:
    """A scalar factor in a product: negative values in parentheses ("+ (-0.8)\\,e", not "+ -0.8\\,e")."""
    s = fmt(float(x))
    return f"({s})" if s.startswith("-") else s


def tex_vec(v) -> str:
    return r"\begin{pmatrix}" + r"\\ ".join(fmt(float(x)) for x in v) + r"\end{pmatrix}"


def tex_mat(M) -> str:
    rows = [" & ".join(fmt(float(x)) for x in row) for row in np.asarray(M)]
    return r"\begin{bmatrix}" + r"\\ ".join(rows) + r"\end{bmatrix}"


def tex_val(v) -> str:
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        return fmt(float(a))
    if a.ndim == 1:
        return tex_vec(a)
    return tex_mat(a)


def sym(name: str, frame, sub) -> str:
    """ᶠname_sub in LaTeX, e.g. sym(r'\\vec\\omega', 2, 2) → {}^{2}\\vec\\omega_{2}."""
    pre = f"{{}}^{{{frame}}}" if frame is not None else ""
    return f"{pre}{name}_{{{sub}}}"


def rot(to, frm) -> str:
    """ᵗᵒ_ᶠʳᵒᵐR: the rotation that takes coordinates in {frm} to {to}."""
    return f"{{}}^{{{to}}}_{{{frm}}}R"


# --- the records -------------------------------------------------------------------------------------


def _rec(kind, index, quantity, joint, latex, numbers, inputs, result, anchor, frame_T, com_T=None):
    T = frame_T if anchor == "origin" else com_T
    R = frame_T[:3, :3]
    value = np.asarray(result["value"], dtype=float)
    rec = {
        "id": f"{kind}.{quantity}",
        "pass": kind,
        "index": index,
        "quantity": quantity,
        "joint": joint,
        "latex": latex,
        "latex_numbers": numbers,
        "inputs": [{**i, "value": np.asarray(i["value"], dtype=float).tolist()} for i in inputs],
        "result": {**result, "value": value.tolist()},
        "anchor": anchor,
        "anchor_world": T[:3, 3].tolist(),
        "vector_world": (R @ value).tolist() if value.shape == (3,) else None,
    }
    note = SLIDE_NOTES.get(rec["id"])
    if note:
        rec["slide_note"] = note
    simp = SIMPLIFICATIONS.get((quantity, joint))
    if simp:
        rec["simplification"] = simp
    return rec


def explain(robot: Robot, trace: Trace, q, qd, qdd, *, gravity=None, f_N=None, n_N=None) -> list[dict]:
    """All equation records of one Newton–Euler run, in the order of the lecture's algorithm."""
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    n = robot.dof
    T = frame_poses(robot, q)
    vd0 = base_acceleration(robot, gravity)
    zero = np.zeros(3)
    fwd, geo = trace.forward, trace.geometry
    recs: list[dict] = []
    for i in range(1, n + 1):
        p = i - 1
        joint = robot.joints[p]
        e = joint.axis
        R_pi = geo[p, :3, :]  # ᵖ_iR
        u = geo[p, 3, :]  # ᵖu_i
        w_p, wd_p, vd_p = (zero, zero, vd0) if p == 0 else (fwd[p - 1, 0], fwd[p - 1, 1], fwd[p - 1, 2])
        w, wd, vd, vd_c, f_c, n_c = fwd[p]
        link = robot.links[p]
        com_T = T[i] @ _translation(link.u_c)
        R_ip = rot(i, p)
        ez = sym(r"\vec e", p, f"z_{{{p}}}")
        tdot, tddot = (rf"\dot\theta_{{{i}}}", rf"\ddot\theta_{{{i}}}") if joint.type == "revolute" else \
            (rf"\dot d_{{{i}}}", rf"\ddot d_{{{i}}}")
        W_p = sym(r"\vec\omega", p, p)
        Wd_p = sym(r"\dot{\vec\omega}", p, p)
        res = lambda name, val, unit_key, frame=i: {  # noqa: E731
            "symbol": name, "value": val, "frame": frame, "unit": UNITS[unit_key]}
        inp = lambda name, val, unit, frame: {  # noqa: E731
            "symbol": name, "value": val, "frame": frame, "unit": unit}
        Rt = R_pi.T
        jvel = "rad/s" if joint.type == "revolute" else "m/s"
        jacc = "rad/s²" if joint.type == "revolute" else "m/s²"
        # ω
        W_i = sym(r"\vec\omega", i, i)
        if joint.type == "revolute":
            latex = rf"{W_i} = {R_ip}\,({W_p} + {tdot}\,{ez})"
            nums = rf"{W_i} = {tex_mat(Rt)}\,({tex_vec(w_p)} + {coef(qd[p])}\,{tex_vec(e)}) = {tex_vec(w)}"
            ins = [inp(R_ip, Rt, "", None), inp(W_p, w_p, "rad/s", p), inp(tdot, qd[p], jvel, None),
                   inp(ez, e, "", p)]
        else:
            latex = rf"{W_i} = {R_ip}\,{W_p}"
            nums = rf"{W_i} = {tex_mat(Rt)}\,{tex_vec(w_p)} = {tex_vec(w)}"
            ins = [inp(R_ip, Rt, "", None), inp(W_p, w_p, "rad/s", p)]
        recs.append(_rec("forward", i, "omega", joint.type, latex, nums, ins, res(W_i, w, "omega"),
                         "origin", T[i]))
        # ω̇
        Wd_i = sym(r"\dot{\vec\omega}", i, i)
        if joint.type == "revolute":
            latex = rf"{Wd_i} = {R_ip}\,({Wd_p} + {tddot}\,{ez} + {W_p}\times {tdot}\,{ez})"
            nums = (rf"{Wd_i} = {tex_mat(Rt)}\,({tex_vec(wd_p)} + {coef(qdd[p])}\,{tex_vec(e)} + "
                    rf"{tex_vec(w_p)}\times {coef(qd[p])}\,{tex_vec(e)}) = {tex_vec(wd)}")
            ins = [inp(R_ip, Rt, "", None), inp(Wd_p, wd_p, "rad/s²", p), inp(tddot, qdd[p], jacc, None),
                   inp(W_p, w_p, "rad/s", p), inp(tdot, qd[p], jvel, None), inp(ez, e, "", p)]
        else:
            latex = rf"{Wd_i} = {R_ip}\,{Wd_p}"
            nums = rf"{Wd_i} = {tex_mat(Rt)}\,{tex_vec(wd_p)} = {tex_vec(wd)}"
            ins = [inp(R_ip, Rt, "", None), inp(Wd_p, wd_p, "rad/s²", p)]
        recs.append(_rec("forward", i, "omegad", joint.type, latex, nums, ins, res(Wd_i, wd, "omegad"),
                         "origin", T[i]))
        # v̇ (with ᵖω_i, ᵖω̇_i: link i's rotation expressed in {p})
        if joint.type == "revolute":
            w_pi = w_p + qd[p] * e
            wd_pi = wd_p + qdd[p] * e + np.cross(w_p, qd[p] * e)
        else:
            w_pi, wd_pi = w_p, wd_p
        V_i, V_p = sym(r"\dot{\vec v}", i, i), sym(r"\dot{\vec v}", p, p)
        Wpi, Wdpi, U = sym(r"\vec\omega", p, i), sym(r"\dot{\vec\omega}", p, i), sym(r"\vec u", p, i)
        if joint.type == "revolute":
            latex = rf"{V_i} = {R_ip}\,({V_p} + {Wdpi}\times {U} + {Wpi}\times({Wpi}\times {U}))"
            nums = (rf"{V_i} = {tex_mat(Rt)}\,({tex_vec(vd_p)} + {tex_vec(wd_pi)}\times {tex_vec(u)} + "
                    rf"{tex_vec(w_pi)}\times({tex_vec(w_pi)}\times {tex_vec(u)})) = {tex_vec(vd)}")
            ins = [inp(R_ip, Rt, "", None), inp(V_p, vd_p, "m/s²", p), inp(Wdpi, wd_pi, "rad/s²", p),
                   inp(Wpi, w_pi, "rad/s", p), inp(U, u, "m", p)]
        else:
            latex = (rf"{V_i} = {R_ip}\,({V_p} + {tddot}\,{ez} + {Wdpi}\times {U} + "
                     rf"{Wpi}\times({Wpi}\times {U}) + 2\,{Wpi}\times {tdot}\,{ez})")
            nums = (rf"{V_i} = {tex_mat(Rt)}\,({tex_vec(vd_p)} + {coef(qdd[p])}\,{tex_vec(e)} + "
                    rf"{tex_vec(wd_pi)}\times {tex_vec(u)} + {tex_vec(w_pi)}\times({tex_vec(w_pi)}\times "
                    rf"{tex_vec(u)}) + 2\,{tex_vec(w_pi)}\times {coef(qd[p])}\,{tex_vec(e)}) = {tex_vec(vd)}")
            ins = [inp(R_ip, Rt, "", None), inp(V_p, vd_p, "m/s²", p), inp(tddot, qdd[p], jacc, None),
                   inp(Wdpi, wd_pi, "rad/s²", p), inp(Wpi, w_pi, "rad/s", p), inp(U, u, "m", p),
                   inp(tdot, qd[p], jvel, None), inp(ez, e, "", p)]
        recs.append(_rec("forward", i, "vd", joint.type, latex, nums, ins, res(V_i, vd, "vd"),
                         "origin", T[i]))
        # v̇_C
        VC, UC = sym(r"\dot{\vec v}", i, f"C_{{{i}}}"), sym(r"\vec u", i, f"C_{{{i}}}")
        latex = rf"{VC} = {V_i} + {Wd_i}\times {UC} + {W_i}\times({W_i}\times {UC})"
        nums = (rf"{VC} = {tex_vec(vd)} + {tex_vec(wd)}\times {tex_vec(link.u_c)} + {tex_vec(w)}\times"
                rf"({tex_vec(w)}\times {tex_vec(link.u_c)}) = {tex_vec(vd_c)}")
        ins = [inp(V_i, vd, "m/s²", i), inp(Wd_i, wd, "rad/s²", i), inp(W_i, w, "rad/s", i),
               inp(UC, link.u_c, "m", i)]
        recs.append(_rec("forward", i, "vd_c", joint.type, latex, nums, ins, res(VC, vd_c, "vd_c"),
                         "com", T[i], com_T))
        # f_C
        FC = sym(r"\vec f", i, f"C_{{{i}}}")
        latex = rf"{FC} = m_{{{i}}}\,{VC}"
        nums = rf"{FC} = {coef(link.mass)}\,{tex_vec(vd_c)} = {tex_vec(f_c)}"
        ins = [inp(f"m_{{{i}}}", link.mass, "kg", None), inp(VC, vd_c, "m/s²", i)]
        recs.append(_rec("forward", i, "f_c", joint.type, latex, nums, ins, res(FC, f_c, "f_c"),
                         "com", T[i], com_T))
        # n_C
        NC, IC = sym(r"\vec n", i, f"C_{{{i}}}"), f"{{}}^{{C_{{{i}}}}}I"
        latex = rf"{NC} = {IC}\,{Wd_i} + {W_i}\times {IC}\,{W_i}"
        nums = (rf"{NC} = {tex_mat(link.I_c)}\,{tex_vec(wd)} + {tex_vec(w)}\times {tex_mat(link.I_c)}\,"
                rf"{tex_vec(w)} = {tex_vec(n_c)}")
        ins = [inp(IC, link.I_c, "kg·m²", i), inp(Wd_i, wd, "rad/s²", i), inp(W_i, w, "rad/s", i)]
        recs.append(_rec("forward", i, "n_c", joint.type, latex, nums, ins, res(NC, n_c, "n_c"),
                         "com", T[i], com_T))
    # backward pass
    for i in range(n - 1, -1, -1):
        nx = i + 1
        joint = robot.joints[i]
        e = joint.axis
        R = geo[i, :3, :]
        u = geo[i, 3, :]
        f_next, n_next = trace.backward[nx]
        f_c_next, n_c_next = fwd[i, 4], fwd[i, 5]
        Fc, Nc = R @ f_c_next, R @ n_c_next
        uc = u + R @ robot.links[i].u_c
        f_i, n_i = trace.backward[i]
        Rs = rot(i, nx)
        F_i, F_n = sym(r"\vec f", i, i), sym(r"\vec f", nx, nx)
        N_i, N_n = sym(r"\vec n", i, i), sym(r"\vec n", nx, nx)
        FCn, NCn = sym(r"\vec f", i, f"C_{{{nx}}}"), sym(r"\vec n", i, f"C_{{{nx}}}")
        UCn, Un = sym(r"\vec u", i, f"C_{{{nx}}}"), sym(r"\vec u", i, nx)
        inp = lambda name, val, unit, frame: {  # noqa: E731
            "symbol": name, "value": val, "frame": frame, "unit": unit}
        latex = rf"{F_i} = {FCn} + {Rs}\,{F_n}"
        nums = rf"{F_i} = {tex_vec(Fc)} + {tex_mat(R)}\,{tex_vec(f_next)} = {tex_vec(f_i)}"
        ins = [inp(FCn, Fc, "N", i), inp(Rs, R, "", None), inp(F_n, f_next, "N", nx)]
        recs.append(_rec("backward", i, "f", joint.type, latex, nums, ins,
                         {"symbol": F_i, "value": f_i, "frame": i, "unit": "N"}, "origin", T[i]))
        latex = (rf"{N_i} = {NCn} + {Rs}\,{N_n} + {UCn}\times {FCn} + {Un}\times {Rs}\,{F_n}")
        nums = (rf"{N_i} = {tex_vec(Nc)} + {tex_mat(R)}\,{tex_vec(n_next)} + {tex_vec(uc)}\times "
                rf"{tex_vec(Fc)} + {tex_vec(u)}\times {tex_mat(R)}\,{tex_vec(f_next)} = {tex_vec(n_i)}")
        ins = [inp(NCn, Nc, "N·m", i), inp(Rs, R, "", None), inp(N_n, n_next, "N·m", nx),
               inp(UCn, uc, "m", i), inp(FCn, Fc, "N", i), inp(Un, u, "m", i), inp(F_n, f_next, "N", nx)]
        recs.append(_rec("backward", i, "n", joint.type, latex, nums, ins,
                         {"symbol": N_i, "value": n_i, "frame": i, "unit": "N·m"}, "origin", T[i]))
        ez = sym(r"\vec e", i, f"z_{{{i}}}")
        which, val, unit = (N_i, n_i, "N·m") if joint.type == "revolute" else (F_i, f_i, "N")
        latex = rf"\tau_{{{nx}}} = {which}^{{T}}\,{ez}"
        nums = rf"\tau_{{{nx}}} = {tex_vec(val)}^{{T}}\,{tex_vec(e)} = {fmt(trace.tau[i])}"
        ins = [inp(which, val, unit, i), inp(ez, e, "", i)]
        recs.append(_rec("backward", i, "tau", joint.type, latex, nums, ins,
                         {"symbol": rf"\tau_{{{nx}}}", "value": float(trace.tau[i]), "frame": None,
                          "unit": unit}, "origin", T[i]))
        recs[-1]["vector_world"] = (T[i][:3, :3] @ (e * trace.tau[i])).tolist()
    if robot.armature.any():
        recs.append({"id": "armature", "note": {
            "de": "Zusätzlich enthält τ die reflektierte Motorträgheit I_a·θ̈ (Motormodell an).",
            "en": "τ also contains the reflected rotor inertia I_a·θ̈ (motor model on)."}})
    return recs


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def lecture_example_symbols(robot: Robot, q, qd, qdd, gravity=None) -> dict | None:
    """For the lecture's two-link arm: the slide's symbolic ¹v̇_1 and ¹v̇_C1 and their values."""
    if robot.id != "lecture-2link":
        return None
    a1 = float(robot.dh[0]["a"])
    g = float(base_acceleration(robot, gravity)[1])  # ⁰v̇_0 = g·⁰e_y0
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    return {
        "vd_1": {
            "latex": r"{}^1\dot{\vec v}_1 = \begin{pmatrix} s_1 g - \dot\theta_1^2 a_1\\ "
                     r"c_1 g + \ddot\theta_1 a_1\\ 0\end{pmatrix}",
            "value": [s1 * g - qd[0] ** 2 * a1, c1 * g + qdd[0] * a1, 0.0],
        },
        "vd_c1": {
            "latex": r"{}^1\dot{\vec v}_{C_1} = \begin{pmatrix} s_1 g - \dot\theta_1^2 \frac{a_1}{2}\\ "
                     r"c_1 g + \ddot\theta_1 \frac{a_1}{2}\\ 0\end{pmatrix}",
            "value": [s1 * g - qd[0] ** 2 * a1 / 2, c1 * g + qdd[0] * a1 / 2, 0.0],
        },
        "symbols": {"a_1": a1, "g": g, "theta_1": float(q[0]), "dtheta_1": float(qd[0]),
                    "ddtheta_1": float(qdd[0])},
    }


# --- exports -----------------------------------------------------------------------------------------

CSV_FIELDS = ("pass", "index", "quantity", "frame", "unit", "x", "y", "z")


def export_rows(steps: list[dict]) -> list[dict]:
    """The API's step records flattened to one row per quantity (vectors as x, y, z; τ in x)."""
    rows = []
    for s in steps:
        for name, val in s["quantities"].items():
            v = np.atleast_1d(np.asarray(val, dtype=float))
            unit = UNITS.get(name, "N·m" if s.get("joint") == "revolute" else "N")
            rows.append({"pass": s["pass"], "index": s["index"], "quantity": name,
                         "frame": "" if name == "tau" else s["index"], "unit": unit,
                         "x": repr(float(v[0])), "y": repr(float(v[1])) if v.size > 1 else "",
                         "z": repr(float(v[2])) if v.size > 2 else ""})
    return rows


def to_csv(steps: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    w.writerows(export_rows(steps))
    return buf.getvalue()


def from_csv(text: str) -> list[dict]:
    """Parse :func:`to_csv` output back into step records (for round-trip checks and tools)."""
    steps: dict[tuple, dict] = {}
    for row in csv.DictReader(io.StringIO(text)):
        key = (row["pass"], int(row["index"]))
        s = steps.setdefault(key, {"pass": row["pass"], "index": int(row["index"]), "quantities": {}})
        vals = [float(row[c]) for c in ("x", "y", "z") if row[c] != ""]
        s["quantities"][row["quantity"]] = vals[0] if row["quantity"] == "tau" else vals
    return list(steps.values())


def to_json(steps: list[dict], tau) -> str:
    return json.dumps({"tau": np.asarray(tau, dtype=float).tolist(), "steps": steps}, indent=1)


QUANTITY_TEX = {
    "omega": r"\vec\omega", "omegad": r"\dot{\vec\omega}", "vd": r"\dot{\vec v}",
    "vd_c": r"\dot{\vec v}_{C}", "f_c": r"\vec f_{C}", "n_c": r"\vec n_{C}", "f": r"\vec f",
    "n": r"\vec n", "tau": r"\tau",
}


def to_latex(steps: list[dict], robot_name: str = "") -> str:
    """A LaTeX ``tabular`` of the whole trace (for exercise sheets); values to 4 significant digits."""
    lines = [
        "% Newton-Euler trace" + (f" for {robot_name}" if robot_name else "") + " (RoboDyn Lab)",
        r"\begin{tabular}{llllrrr}",
        r"\hline",
        r"pass & $i$ & quantity & unit & $x$ & $y$ & $z$ \\",
        r"\hline",
    ]
    for r in export_rows(steps):
        idx = int(r["index"])
        name = r["quantity"]
        if name == "tau":
            symbol = rf"$\tau_{{{idx + 1}}}$"
        elif name in ("vd_c", "f_c", "n_c"):
            base = QUANTITY_TEX[name].replace("_{C}", "")
            symbol = rf"${{}}^{{{idx}}}{base}_{{C_{{{idx}}}}}$"
        else:
            symbol = rf"${{}}^{{{idx}}}{QUANTITY_TEX[name]}_{{{idx}}}$"
        vals = [fmt(float(r[c])) if r[c] else "" for c in ("x", "y", "z")]
        unit = r["unit"].replace("²", r"$^2$").replace("·", r"$\cdot$")
        lines.append(f"{r['pass']} & {idx} & {symbol} & {unit} & " + " & ".join(
            f"${v}$" if v else "" for v in vals) + r" \\")
    lines += [r"\hline", r"\end{tabular}", ""]
    return "\n".join(lines)
