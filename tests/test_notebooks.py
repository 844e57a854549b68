"""The notebooks in notebooks/ run top to bottom under nbclient, in one ipykernel of this interpreter
(the project's venv), and say what they should: the example notebook asserts its numbers against the
app's /dynamics and /rnea to 1e-12; the exercise notebooks hold the skeletons of exercises/ and their
check names what is missing (and passes with a correct solution in place of the skeleton)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import nbformat
import pytest
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
FIX = ROOT / "tests" / "fixtures" / "exercises"
_spec = importlib.util.spec_from_file_location("robodyn_notebooks_build", NOTEBOOKS / "build.py")
build = importlib.util.module_from_spec(_spec)  # notebooks/build.py writes the notebooks
_spec.loader.exec_module(build)


@pytest.fixture(scope="module")
def kernel(tmp_path_factory, monkeypatch_module):
    """One ipykernel of ``sys.executable`` (a kernel spec of its own, not whatever 'python3' is)."""
    specs = tmp_path_factory.mktemp("jupyter")
    (specs / "kernels" / "robodyn").mkdir(parents=True)
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "language": "python",
    }
    (specs / "kernels" / "robodyn" / "kernel.json").write_text(
        json.dumps({**spec, "display_name": "RoboDyn"})
    )
    monkeypatch_module.setenv("JUPYTER_PATH", str(specs))
    km = KernelManager(kernel_name="robodyn")
    km.start_kernel(cwd=str(tmp_path_factory.mktemp("cwd")))
    yield km
    km.shutdown_kernel(now=True)


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


def run(nb, km) -> list[str]:
    """Execute ``nb`` in ``km``'s kernel; the text of every code cell's outputs."""
    NotebookClient(nb, km=km, timeout=180).execute()
    texts = []
    for cell in nb.cells:
        if cell.cell_type == "code":
            parts = [o.get("text") or o.get("data", {}).get("text/plain", "") for o in cell.outputs]
            texts.append("".join(parts))
    return texts


def test_the_committed_notebooks_are_what_build_writes():
    made = build.all_notebooks()
    assert sorted(made) == sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))
    for name, nb in made.items():
        stored = nbformat.read(NOTEBOOKS / name, as_version=4)
        assert [c.source for c in stored.cells] == [c.source for c in nb.cells], name


def test_the_example_notebook_matches_the_api(kernel):
    out = run(nbformat.read(NOTEBOOKS / "00_dynamics.ipynb", as_version=4), kernel)
    text = "\n".join(out)
    line = next(x for x in text.splitlines() if x.startswith("largest difference to /dynamics and /rnea:"))
    assert float(line.rsplit(":", 1)[1]) <= 1e-12, line
    assert "127.0.0.1" in text and "pendulum-run.html" in text and "puma-walk.html" in text


@pytest.mark.parametrize("exercise", list(build.EXERCISE_NOTEBOOKS))
def test_exercise_notebooks_check_the_skeleton_and_a_solution(kernel, exercise):
    name = next(n for n in build.all_notebooks() if exercise.replace("-", "_") in n)
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    out = run(nb, kernel)
    assert f"FAIL {exercise}:" in out[1] and "not implemented" in out[1]
    ref = {"cuboid": "cuboid_ref.py", "steiner": "steiner_ref.py"}.get(
        exercise, f"{exercise.replace('-', '_')}_ref.py"
    )
    solved = nbformat.read(NOTEBOOKS / name, as_version=4)
    solved.cells[1].source = (FIX / ref).read_text()
    out = run(solved, kernel)
    assert out[1].startswith(f"PASS {exercise}: all"), out[1]
