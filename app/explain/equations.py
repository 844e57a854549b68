"""The Newton–Euler trace explained equation by equation, for the stepper and for exercise sheets.

For each forward step (link i = 1 … n) six equations — ⁱω_i, ⁱω̇_i, ⁱv̇_i, ⁱv̇_Ci, ⁱf_Ci, ⁱn_Ci — and
for each backward step (i = n-1 … 0) three — ⁱf_i, ⁱn_i, τ_{i+1} (the keys of ``app.notation.FORWARD``
and ``BACKWARD``). Every equation record carries the lecture's equation (LaTeX, with this step's
indices), the same equation with the numbers substituted, the inputs and the result with frame and unit,
and where to draw the vector in the root ("world") frame: at the frame origin for ω, ω̇, v̇, f, n; at
the centre of mass for v̇_C, f_C, n_C. Symbols and units come from :mod:`app.notation`, the slide notes
from :mod:`.notes`.

The numbers are read from :class:`~app.dynamics.newton_euler.Trace`; nothing is recomputed here except
the intermediate sums the slides write inside the brackets (e.g. ⁱ⁻¹ω_i = ⁱ⁻¹ω_{i-1} + θ̇_i e_z).

>>> from app.dynamics.library import builtin_robot
>>> from app.dynamics.newton_euler import newton_euler
>>> robot = builtin_robot("lecture-2link")
>>> q, qd, qdd = [0.3, 0.2], [1.0, 0.5], [0.0, 0.0]
>>> recs = explain(robot, newton_euler(robot, q, qd, qdd), q, qd, qdd)
>>> len(recs), recs[0]["id"], recs[0]["result"]["unit"], recs[-1]["id"]
(18, 'forward.omega', 'rad/s', 'backward.tau')
>>> print(recs[0]["latex"])
{}^{1}\\vec\\omega_{1} = {}^{1}_{0}R\\,({}^{0}\\vec\\omega_{0} + \\dot\\theta_{1}\\,{}^{0}\\vec e_{z_{0}})
"""

from __future__ import annotations

import numpy as np

from app.dynamics.chain import Robot, frame_poses
from app.dynamics.newton_euler import Trace, base_acceleration
from app.notation import JOINT_VARIABLE, QUANTITIES, symbol_tex, unit

from .notes import ARMATURE_NOTE, SIMPLIFICATIONS, SLIDE_NOTES
from .tex import coef, fmt, rot, sym, tex_mat, tex_vec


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


def _inp(symbol: str, value, unit_text: str, frame) -> dict:
    """One input of an equation: its symbol (LaTeX), value, unit and frame (None: no frame)."""
    return {"symbol": symbol, "value": value, "frame": frame, "unit": unit_text}


def _res(symbol: str, value, key: str, frame, prismatic: bool = False) -> dict:
    """The result of an equation, with the unit of quantity ``key`` from the notation table."""
    return {"symbol": symbol, "value": value, "frame": frame, "unit": unit(key, prismatic)}


def _base(key: str) -> str:
    """The quantity's bare TeX symbol (no frame, no index), e.g. ``\\vec f`` for ``f_c``."""
    return QUANTITIES[key].tex_base


def _joint_rates(joint_type: str, i: int) -> tuple[str, str]:
    """θ̇_i, θ̈_i (revolute) or ḋ_i, d̈_i (prismatic) in TeX; the joint variable from the notation table."""
    v = JOINT_VARIABLE["tex"][joint_type]
    v = v if v.startswith("\\") else " " + v  # \dot\theta, but \dot d
    return rf"\dot{v}_{{{i}}}", rf"\ddot{v}_{{{i}}}"


def _axis(i: int) -> str:
    return sym(r"\vec e", i, f"z_{{{i}}}")


def explain(robot: Robot, trace: Trace, q, qd, qdd, *, gravity=None, f_N=None, n_N=None) -> list[dict]:
    """All equation records of one Newton–Euler run, in the order of the lecture's algorithm."""
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    T = frame_poses(robot, q)
    recs = _forward(robot, trace, q, qd, qdd, T, base_acceleration(robot, gravity))
    recs += _backward(robot, trace, T)
    if robot.armature.any():
        recs.append({"id": "armature", "note": ARMATURE_NOTE})
    return recs


def _forward(robot: Robot, trace: Trace, q, qd, qdd, T, vd0) -> list[dict]:
    zero = np.zeros(3)
    fwd = trace.forward
    u_omega, u_omegad, u_vd = unit("omega"), unit("omegad"), unit("vd")
    recs: list[dict] = []
    for i in range(1, robot.dof + 1):
        p = i - 1
        joint = robot.joints[p]
        revolute = joint.type == "revolute"
        e = joint.axis
        Rt = trace.R_i_ip1[p].T  # ⁱ_pR
        u = trace.u_next[p]  # ᵖu_i
        w_p, wd_p, vd_p = (zero, zero, vd0) if p == 0 else (fwd[p - 1, 0], fwd[p - 1, 1], fwd[p - 1, 2])
        w, wd, vd, vd_c, f_c, n_c = fwd[p]
        link = robot.links[p]
        com_T = T[i] @ _translation(link.u_c)
        R_ip = rot(i, p)
        ez = _axis(p)
        tdot, tddot = _joint_rates(joint.type, i)
        jvel, jacc = ("rad/s", "rad/s²") if revolute else ("m/s", "m/s²")
        W_p, Wd_p, V_p = symbol_tex("omega", p), symbol_tex("omegad", p), symbol_tex("vd", p)
        W_i, Wd_i, V_i = symbol_tex("omega", i), symbol_tex("omegad", i), symbol_tex("vd", i)
        R_in = _inp(R_ip, Rt, "", None)
        # ω
        if revolute:
            latex = rf"{W_i} = {R_ip}\,({W_p} + {tdot}\,{ez})"
            nums = rf"{W_i} = {tex_mat(Rt)}\,({tex_vec(w_p)} + {coef(qd[p])}\,{tex_vec(e)}) = {tex_vec(w)}"
            ins = [R_in, _inp(W_p, w_p, u_omega, p), _inp(tdot, qd[p], jvel, None), _inp(ez, e, "", p)]
        else:
            latex = rf"{W_i} = {R_ip}\,{W_p}"
            nums = rf"{W_i} = {tex_mat(Rt)}\,{tex_vec(w_p)} = {tex_vec(w)}"
            ins = [R_in, _inp(W_p, w_p, u_omega, p)]
        recs.append(
            _rec(
                "forward", i, "omega", joint.type, latex, nums, ins, _res(W_i, w, "omega", i), "origin", T[i]
            )
        )
        # ω̇
        if revolute:
            latex = rf"{Wd_i} = {R_ip}\,({Wd_p} + {tddot}\,{ez} + {W_p}\times {tdot}\,{ez})"
            nums = (
                rf"{Wd_i} = {tex_mat(Rt)}\,({tex_vec(wd_p)} + {coef(qdd[p])}\,{tex_vec(e)} + "
                rf"{tex_vec(w_p)}\times {coef(qd[p])}\,{tex_vec(e)}) = {tex_vec(wd)}"
            )
            ins = [
                R_in,
                _inp(Wd_p, wd_p, u_omegad, p),
                _inp(tddot, qdd[p], jacc, None),
                _inp(W_p, w_p, u_omega, p),
                _inp(tdot, qd[p], jvel, None),
                _inp(ez, e, "", p),
            ]
        else:
            latex = rf"{Wd_i} = {R_ip}\,{Wd_p}"
            nums = rf"{Wd_i} = {tex_mat(Rt)}\,{tex_vec(wd_p)} = {tex_vec(wd)}"
            ins = [R_in, _inp(Wd_p, wd_p, u_omegad, p)]
        recs.append(
            _rec(
                "forward",
                i,
                "omegad",
                joint.type,
                latex,
                nums,
                ins,
                _res(Wd_i, wd, "omegad", i),
                "origin",
                T[i],
            )
        )
        # v̇ (with ᵖω_i, ᵖω̇_i: link i's rotation expressed in {p})
        if revolute:
            w_pi = w_p + qd[p] * e
            wd_pi = wd_p + qdd[p] * e + np.cross(w_p, qd[p] * e)
        else:
            w_pi, wd_pi = w_p, wd_p
        Wpi, Wdpi = sym(_base("omega"), p, i), sym(_base("omegad"), p, i)
        U = sym(r"\vec u", p, i)
        if revolute:
            latex = rf"{V_i} = {R_ip}\,({V_p} + {Wdpi}\times {U} + {Wpi}\times({Wpi}\times {U}))"
            nums = (
                rf"{V_i} = {tex_mat(Rt)}\,({tex_vec(vd_p)} + {tex_vec(wd_pi)}\times {tex_vec(u)} + "
                rf"{tex_vec(w_pi)}\times({tex_vec(w_pi)}\times {tex_vec(u)})) = {tex_vec(vd)}"
            )
            ins = [
                R_in,
                _inp(V_p, vd_p, u_vd, p),
                _inp(Wdpi, wd_pi, u_omegad, p),
                _inp(Wpi, w_pi, u_omega, p),
                _inp(U, u, "m", p),
            ]
        else:
            latex = (
                rf"{V_i} = {R_ip}\,({V_p} + {tddot}\,{ez} + {Wdpi}\times {U} + "
                rf"{Wpi}\times({Wpi}\times {U}) + 2\,{Wpi}\times {tdot}\,{ez})"
            )
            nums = (
                rf"{V_i} = {tex_mat(Rt)}\,({tex_vec(vd_p)} + {coef(qdd[p])}\,{tex_vec(e)} + "
                rf"{tex_vec(wd_pi)}\times {tex_vec(u)} + {tex_vec(w_pi)}\times({tex_vec(w_pi)}\times "
                rf"{tex_vec(u)}) + 2\,{tex_vec(w_pi)}\times {coef(qd[p])}\,{tex_vec(e)}) = {tex_vec(vd)}"
            )
            ins = [
                R_in,
                _inp(V_p, vd_p, u_vd, p),
                _inp(tddot, qdd[p], jacc, None),
                _inp(Wdpi, wd_pi, u_omegad, p),
                _inp(Wpi, w_pi, u_omega, p),
                _inp(U, u, "m", p),
                _inp(tdot, qd[p], jvel, None),
                _inp(ez, e, "", p),
            ]
        recs.append(
            _rec("forward", i, "vd", joint.type, latex, nums, ins, _res(V_i, vd, "vd", i), "origin", T[i])
        )
        # v̇_C
        VC, UC = symbol_tex("vd_c", i), sym(r"\vec u", i, f"C_{{{i}}}")
        latex = rf"{VC} = {V_i} + {Wd_i}\times {UC} + {W_i}\times({W_i}\times {UC})"
        nums = (
            rf"{VC} = {tex_vec(vd)} + {tex_vec(wd)}\times {tex_vec(link.u_c)} + {tex_vec(w)}\times"
            rf"({tex_vec(w)}\times {tex_vec(link.u_c)}) = {tex_vec(vd_c)}"
        )
        ins = [
            _inp(V_i, vd, u_vd, i),
            _inp(Wd_i, wd, u_omegad, i),
            _inp(W_i, w, u_omega, i),
            _inp(UC, link.u_c, "m", i),
        ]
        recs.append(
            _rec(
                "forward",
                i,
                "vd_c",
                joint.type,
                latex,
                nums,
                ins,
                _res(VC, vd_c, "vd_c", i),
                "com",
                T[i],
                com_T,
            )
        )
        # f_C
        FC = symbol_tex("f_c", i)
        latex = rf"{FC} = m_{{{i}}}\,{VC}"
        nums = rf"{FC} = {coef(link.mass)}\,{tex_vec(vd_c)} = {tex_vec(f_c)}"
        ins = [_inp(f"m_{{{i}}}", link.mass, "kg", None), _inp(VC, vd_c, u_vd, i)]
        recs.append(
            _rec(
                "forward", i, "f_c", joint.type, latex, nums, ins, _res(FC, f_c, "f_c", i), "com", T[i], com_T
            )
        )
        # n_C
        NC, IC = symbol_tex("n_c", i), f"{{}}^{{C_{{{i}}}}}I"
        latex = rf"{NC} = {IC}\,{Wd_i} + {W_i}\times {IC}\,{W_i}"
        nums = (
            rf"{NC} = {tex_mat(link.I_c)}\,{tex_vec(wd)} + {tex_vec(w)}\times {tex_mat(link.I_c)}\,"
            rf"{tex_vec(w)} = {tex_vec(n_c)}"
        )
        ins = [_inp(IC, link.I_c, "kg·m²", i), _inp(Wd_i, wd, u_omegad, i), _inp(W_i, w, u_omega, i)]
        recs.append(
            _rec(
                "forward", i, "n_c", joint.type, latex, nums, ins, _res(NC, n_c, "n_c", i), "com", T[i], com_T
            )
        )
    return recs


def _backward(robot: Robot, trace: Trace, T) -> list[dict]:
    fwd = trace.forward
    u_f, u_n = unit("f"), unit("n")
    recs: list[dict] = []
    for i in range(robot.dof - 1, -1, -1):
        nx = i + 1
        joint = robot.joints[i]
        prismatic = joint.type == "prismatic"
        e = joint.axis
        R = trace.R_i_ip1[i]
        u = trace.u_next[i]
        f_next, n_next = trace.backward[nx]
        Fc, Nc = R @ fwd[i, 4], R @ fwd[i, 5]  # link i+1's f_C, n_C rotated into {i}
        uc = u + R @ robot.links[i].u_c
        f_i, n_i = trace.backward[i]
        Rs = rot(i, nx)
        F_i, F_n = symbol_tex("f", i), symbol_tex("f", nx)
        N_i, N_n = symbol_tex("n", i), symbol_tex("n", nx)
        FCn, NCn = sym(_base("f_c"), i, f"C_{{{nx}}}"), sym(_base("n_c"), i, f"C_{{{nx}}}")
        UCn, Un = sym(r"\vec u", i, f"C_{{{nx}}}"), sym(r"\vec u", i, nx)
        latex = rf"{F_i} = {FCn} + {Rs}\,{F_n}"
        nums = rf"{F_i} = {tex_vec(Fc)} + {tex_mat(R)}\,{tex_vec(f_next)} = {tex_vec(f_i)}"
        ins = [_inp(FCn, Fc, u_f, i), _inp(Rs, R, "", None), _inp(F_n, f_next, u_f, nx)]
        recs.append(
            _rec("backward", i, "f", joint.type, latex, nums, ins, _res(F_i, f_i, "f", i), "origin", T[i])
        )
        latex = rf"{N_i} = {NCn} + {Rs}\,{N_n} + {UCn}\times {FCn} + {Un}\times {Rs}\,{F_n}"
        nums = (
            rf"{N_i} = {tex_vec(Nc)} + {tex_mat(R)}\,{tex_vec(n_next)} + {tex_vec(uc)}\times "
            rf"{tex_vec(Fc)} + {tex_vec(u)}\times {tex_mat(R)}\,{tex_vec(f_next)} = {tex_vec(n_i)}"
        )
        ins = [
            _inp(NCn, Nc, u_n, i),
            _inp(Rs, R, "", None),
            _inp(N_n, n_next, u_n, nx),
            _inp(UCn, uc, "m", i),
            _inp(FCn, Fc, u_f, i),
            _inp(Un, u, "m", i),
            _inp(F_n, f_next, u_f, nx),
        ]
        recs.append(
            _rec("backward", i, "n", joint.type, latex, nums, ins, _res(N_i, n_i, "n", i), "origin", T[i])
        )
        ez = _axis(i)
        which, val, unit_text = (F_i, f_i, u_f) if prismatic else (N_i, n_i, u_n)
        tau_i = symbol_tex("tau", i)
        latex = rf"{tau_i} = {which}^{{T}}\,{ez}"
        nums = rf"{tau_i} = {tex_vec(val)}^{{T}}\,{tex_vec(e)} = {fmt(trace.tau[i])}"
        ins = [_inp(which, val, unit_text, i), _inp(ez, e, "", i)]
        res = _res(tau_i, float(trace.tau[i]), "tau", None, prismatic)
        recs.append(_rec("backward", i, "tau", joint.type, latex, nums, ins, res, "origin", T[i]))
        recs[-1]["vector_world"] = (T[i][:3, :3] @ (e * trace.tau[i])).tolist()
    return recs


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def lecture_example_symbols(robot: Robot, q, qd, qdd, gravity=None) -> dict | None:
    """For the lecture's two-link arm: the slide's symbolic ¹v̇_1 and ¹v̇_C1 and their values (m/s²).

    >>> from app.dynamics.library import builtin_robot
    >>> ex = lecture_example_symbols(builtin_robot("lecture-2link"), [0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    >>> [float(x) for x in ex["vd_1"]["value"]], ex["symbols"]["g"]
    ([0.0, 9.81, 0.0], 9.81)
    """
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
        "symbols": {
            "a_1": a1,
            "g": g,
            "theta_1": float(q[0]),
            "dtheta_1": float(qd[0]),
            "ddtheta_1": float(qdd[0]),
        },
    }
