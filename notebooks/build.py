"""Writes the notebooks of this folder: ``python notebooks/build.py`` (tests/test_notebooks.py checks
that the committed notebooks are what this writes, so the exercise skeletons never drift from
``exercises/``). Outputs are not stored: run them in Jupyter (``pip install -e '.[notebook]'``)."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent
EXERCISES = HERE.parent / "exercises"

INTRO = """# RoboDyn Lab from Python

The lab's numbers without the web app: `app.scripting` loads a robot, computes τ and its parts
(lecture eq. 8.1: τ = M(θ)θ̈ + n(θ, θ̇) + g(θ) + Rθ̇), runs the lecture's Newton–Euler with its whole trace,
simulates, and shows the robot in meshcat with the lab's torque arcs, frames and trace vectors.
SI units; names as in the lecture's notation table (`python -m app.notation`).
"""

DYNAMICS = [
    ("md", INTRO),
    (
        "code",
        """import numpy as np
import app.scripting as rd

puma = rd.load_robot("puma560")
q, qd, qdd = [0.3, -0.4, 0.2, 0.1, 0.5, -0.2], [0.5, -0.3, 0.2, 0.1, -0.4, 0.3], [0.2] * 6
d = rd.dynamics(puma, q, qd, qdd)
print("tau     ", d.tau.round(4))
for part in ("inertial", "coriolis", "gravity", "friction"):
    print(f"{part:8s}", getattr(d, part).round(4))""",
    ),
    ("md", "The teaching Newton–Euler: every vector of both passes, by its name in the notation table."),
    (
        "code",
        """ne = rd.newton_euler(puma, q, qd, qdd)
print("omega of links 1..n in {i}:\\n", ne["omega"].round(4))
print(ne.records()[0])
print(ne.to_csv().splitlines()[:3])""",
    ),
    ("md", "The same numbers as the app's HTTP API (`/dynamics`, `/rnea`), to 1e-12:"),
    (
        "code",
        """from fastapi.testclient import TestClient
from app.api.app import create_app
from app.api.settings import Settings

client = TestClient(create_app(Settings(viewer=False)))
body = {"q": q, "qd": qd, "qdd": qdd}
api = client.post("/api/robots/puma560/dynamics", json=body).json()
parts = ("tau", "inertial", "coriolis", "gravity", "friction")
diff = max(float(np.abs(np.array(api[k]) - getattr(d, k)).max()) for k in parts)
diff = max(diff, float(np.abs(np.array(api["mass_matrix"]) - d.mass_matrix).max()))
steps = client.post("/api/robots/puma560/rnea", json=body).json()["steps"]
for s in steps:
    for key, value in s["quantities"].items():
        row = s["index"] - 1 if s["pass"] == "forward" else s["index"]
        diff = max(diff, float(np.abs(np.array(value) - ne[key][row]).max()))
assert diff <= 1e-12, diff
print(f"largest difference to /dynamics and /rnea: {diff:.1e}")""",
    ),
    ("md", "The direct problem: the pendulum swinging under zero torque keeps its energy."),
    (
        "code",
        """pendulum = rd.load_robot("pendulum")
run = rd.simulate(pendulum, [1.0], [0.0], 1.0, dt=1e-3, every=250)
print("t =", run.t.round(3), "q =", run.q[:, 0].round(4))
drift = float(np.abs(run.total - run.total[0]).max())
assert drift < 1e-6, drift
print(f"energy drift {drift:.1e} J")""",
    ),
    (
        "md",
        "meshcat: the robot with the torque parts as arcs and the lecture frames. `show` starts meshcat's "
        "server on 127.0.0.1 only; `view.update(q=...)` moves it, `view.sliders()` gives ipywidgets sliders.",
    ),
    (
        "code",
        """view = rd.show(puma, rd.State.of(puma, q=q, qd=qd, qdd=qdd))
view.update(q=[0.0, -0.8, 0.4, 0.0, 0.6, 0.0])
try:
    sliders = view.sliders()  # needs ipywidgets (pip install -e '.[notebook]')
except ImportError:
    sliders = None
view""",
    ),
    ("md", "One offline HTML file (no server, no internet): a state, a Newton–Euler walk or a run."),
    (
        "code",
        """import tempfile, pathlib
out = pathlib.Path(tempfile.mkdtemp())
rd.export_html(pendulum, out / "pendulum-run.html", trajectory=run)
rd.export_html(puma, out / "puma-walk.html", walk=True, state={"q": q, "qd": qd, "qdd": qdd})
print(sorted(p.name for p in out.iterdir()))""",
    ),
]

EXERCISE_NOTEBOOKS = {
    "cuboid": ("cuboid_inertia.py", "globals()"),
    "steiner": ("steiner.py", "steiner"),
    "forward-step": ("forward_step.py", "forward_step"),
    "newton-euler": ("newton_euler.py", "newton_euler"),
}


def _split(path: Path) -> tuple[str, str]:
    """(module docstring, the code after it) of an exercise skeleton."""
    src = path.read_text(encoding="utf-8")
    tree = ast.parse(src)
    doc = ast.get_docstring(tree) or ""
    end = tree.body[0].end_lineno if doc else 0
    return doc, "\n".join(src.splitlines()[end:]).strip() + "\n"


def exercise_cells(exercise: str) -> list[tuple[str, str]]:
    file, arg = EXERCISE_NOTEBOOKS[exercise]
    doc, code = _split(EXERCISES / file)
    doc = doc.replace(f"Check:  python -m app check {exercise} exercises/{file}", "").strip()
    cells = [
        ("md", f"# Exercise: {exercise}\n\n```text\n{doc}\n```\n\nWrite your code in the next cell."),
        ("code", code.rstrip()),
        (
            "md",
            "Check it: the same checks as `python -m app check`, with the first wrong step and a link "
            "into the lab's stepper (start the lab with `make run`).",
        ),
        ("code", f"from app.scripting import check\n\nresult = check({exercise!r}, {arg})\nresult"),
    ]
    if exercise in ("forward-step", "newton-euler"):
        cells += [
            ("md", "Your vectors (dark grey) next to the reference ones at the case that failed:"),
            ("code", "result.view() if not result.passed else None"),
        ]
    return cells


def notebook(cells: list[tuple[str, str]]):
    nb = new_notebook(
        cells=[new_markdown_cell(s) if kind == "md" else new_code_cell(s) for kind, s in cells],
        metadata={
            "kernelspec": {
                "name": "python3",
                "display_name": "Python 3 (RoboDyn Lab .venv)",
                "language": "python",
            },
            "language_info": {"name": "python"},
        },
    )
    for k, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{k}"
    return nb


def all_notebooks() -> dict[str, object]:
    out = {"00_dynamics.ipynb": notebook(DYNAMICS)}
    for k, ex in enumerate(EXERCISE_NOTEBOOKS, start=1):
        out[f"{k:02d}_exercise_{ex.replace('-', '_')}.ipynb"] = notebook(exercise_cells(ex))
    return out


def main() -> int:
    for name, nb in all_notebooks().items():
        nbformat.write(nb, HERE / name)
        print("wrote", HERE / name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
