"""One self-contained offline HTML file of a robot: a state, a Newton–Euler walk or a simulation run.

meshcat's static HTML (:class:`.meshcat_view.Recorder`): the viewer's JavaScript inlined, the scene and
its animation as embedded commands — it opens from a file in any browser, with no server and no
internet. Walks and runs are meshcat animations (the "Animations" panel: play, pause, a time scrubber):

* a state: the robot, the torque-part arcs and the lecture frames there, no animation;
* a Newton–Euler walk: one step of the lecture's recursion per second, drawn as the lab's stepper
  draws it (:func:`.stepper_view.draw_step`: the current vector bold, the earlier ones of the pass faint);
* a simulation run: the robot and its arcs (the parts of τ along the run), at most ``max_frames``
  frames spread over the run, in real time.

Per-frame arcs are one line object per frame, shown only at their frame (boolean ``visible`` tracks);
robot nodes, arrowheads and frames move by position/quaternion/scale tracks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from meshcat.animation import Animation

from app.notation import DEFAULT_PARTS, PART_ORDER

from .colors import to_rgb
from .meshcat_view import ROOT, MeshcatView, _Frame
from .stepper_view import draw_step


class _StepLog:
    """A scene for :func:`draw_step` that only notes what one step draws."""

    def __init__(self, size: float):
        self.size, self.drawn = size, []

    def clear_vectors(self):
        self.drawn = []

    def show_vector(self, name, origin, vector, colour="#9467bd", label=None):
        self.drawn.append((name, np.asarray(origin, float), np.asarray(vector, float), colour))

    def set_highlight(self, link):
        pass


def _values(d) -> dict[str, np.ndarray]:
    return {"total": d.tau, **{p: getattr(d, p) for p in PART_ORDER if p != "total"}}


def _visible_tracks(anim: Animation, view: MeshcatView, paths: list[str], shown: list[set[int]]) -> None:
    """``paths[j]`` is visible exactly at the frames in ``shown[j]`` (discrete boolean keyframes)."""
    frames = max((max(s) for s in shown if s), default=0) + 1
    for path, on in zip(paths, shown, strict=True):
        view.vis[path].set_property("visible", 0 in on)
        for k in range(frames):
            if k == 0 or (k in on) != (k - 1 in on):
                with anim.at_frame(view.vis, k) as frame:
                    _Frame(frame[path]).set_property("visible", k in on)


def export_html(
    robot,
    path=None,
    *,
    state=None,
    walk: bool = False,
    trajectory=None,
    parts=DEFAULT_PARTS,
    max_frames: int = 90,
    gravity=None,
    friction=None,
    title: str | None = None,
) -> str:
    """The HTML text (also written to ``path`` when given). ``state``: a :class:`app.scripting.State`
    or mapping (q, qd, qdd, …); ``walk``: animate the Newton–Euler steps at that state;
    ``trajectory``: a simulation run (:class:`app.dynamics.simulate.Trajectory`, with the ``gravity``
    and ``friction`` it ran with) to animate instead."""
    from app.explain.equations import explain
    from app.scripting.core import as_state, dynamics, forward_dynamics, newton_euler

    view = MeshcatView(robot, None, parts=parts)
    anim = Animation()
    if trajectory is not None:
        t = np.asarray(trajectory.t, dtype=float)
        if len(t) < 2:
            raise ValueError("a simulation run needs at least two samples")
        idx = np.unique(np.linspace(0, len(t) - 1, min(max_frames, len(t))).round().astype(int))
        anim = Animation(default_framerate=max(1, round((len(idx) - 1) / max(t[idx[-1]] - t[0], 1e-9))))
        paths = []
        for k, j in enumerate(idx):
            q, qd, tau = trajectory.q[j], trajectory.qd[j], trajectory.tau[j]
            qdd = forward_dynamics(robot, q, qd, tau, gravity=gravity, friction=friction)
            values = _values(dynamics(robot, q, qd, qdd, gravity=gravity, friction=friction))
            if k == 0:
                view.state = as_state(robot, None, q=q, qd=qd, qdd=qdd)
                view.draw(view.vis, q, values, arcs_path=None)
            with anim.at_frame(view.vis, k) as frame:
                view.draw(_Frame(frame), q, values, arcs_path=f"arcs/f{k}")
            paths.append(f"{ROOT}/arcs/f{k}")
        _visible_tracks(anim, view, paths, [{k} for k in range(len(paths))])
        view.vis.set_animation(anim, play=False)
    else:
        view.update(state, gravity=gravity, friction=friction)
        if walk:
            s = view.state
            ne = newton_euler(robot, s)
            eqs = explain(robot, ne.trace, s.q, s.qd, s.qdd, gravity=s.gravity, f_N=s.f_N, n_N=s.n_N)
            log, nodes, shown = _StepLog(view.size), {}, {}
            for k in range(len(eqs)):
                draw_step(log, robot, eqs, k)
                for name, o, v, colour in log.drawn:
                    key = f"{name}-{''.join(f'{round(255 * c):02x}' for c in to_rgb(colour))}"
                    nodes.setdefault(key, (o, v, colour))
                    shown.setdefault(key, set()).add(k)
            for key, (o, v, colour) in nodes.items():
                view.show_vector(key, o, v, colour=colour)
            keys = list(nodes)
            anim = Animation(default_framerate=1)
            _visible_tracks(anim, view, [f"{ROOT}/vectors/{k}" for k in keys], [shown[k] for k in keys])
            view.vis.set_animation(anim, play=False)
    animated = trajectory is not None or walk
    html = view.recorder.static_html(title or f"RoboDyn Lab: {robot.name}", open_controls=animated)
    if path is not None:
        Path(path).write_text(html, encoding="utf-8")
    return html
