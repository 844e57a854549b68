"""``python -m app check``: correct implementations pass, planted errors are pinpointed at the right step,
and a broken file is reported, not crashed on."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from app import check

FIX = Path(__file__).parent / "fixtures" / "exercises"
SKELETONS = Path(__file__).resolve().parents[1] / "exercises"


def run(capsys, *argv) -> tuple[int, dict]:
    code = check.main(["check", *map(str, argv), "--json"])
    return code, json.loads(capsys.readouterr().out)


@pytest.mark.parametrize(
    "exercise, file",
    [
        ("cuboid", "cuboid_ref.py"),
        ("steiner", "steiner_ref.py"),
        ("forward-step", "forward_step_ref.py"),
        ("newton-euler", "newton_euler_ref.py"),
    ],
)
def test_a_correct_implementation_passes(capsys, exercise, file):
    code, rep = run(capsys, exercise, FIX / file)
    assert code == 0 and rep["passed"], rep["message"]
    assert rep["cases"] >= 10


def test_a_missing_coriolis_coupling_term_is_found_at_omegad_of_link_2(capsys):
    """ⁱω_i × θ̇_{i+1}·ⁱe_zi is zero for planar arms; the first spatial arm shows it at ²ω̇_2."""
    code, rep = run(capsys, "newton-euler", FIX / "newton_euler_planted_coupling.py")
    assert code == 1 and not rep["passed"]
    assert rep["message"].startswith("forward pass, link 2, ²ω̇₂: expected")
    assert rep["where"]["robot"] == "puma560"
    assert rep["where"]["step"] == "forward.omegad.2"
    assert "mode=ne" in rep["stepper"] and "step=forward.omegad.2" in rep["stepper"]


def test_a_wrong_moment_balance_is_found_in_the_backward_pass(tmp_path, capsys):
    """The slide's cut-off moment balance (without ⁱu_{i+1} × R·ⁱ⁺¹f_{i+1}) fails at the first i
    where ⁱ⁺¹f_{i+1} ≠ 0: the lecture arm, backward pass, i = 0, ⁰n_0."""
    src = (FIX / "newton_euler_ref.py").read_text()
    planted = src.replace(
        "nn = N + R @ nn + np.cross(u_c, F) + np.cross(u, Rf)", "nn = N + R @ nn + np.cross(u_c, F)"
    )
    assert planted != src
    (tmp_path / "ne_cut.py").write_text(planted)
    code, rep = run(capsys, "newton-euler", tmp_path / "ne_cut.py")
    assert code == 1
    assert rep["message"].startswith("backward pass, i = 0, ⁰n₀: expected")
    assert rep["where"] == {**rep["where"], "robot": "lecture-2link", "pass": "backward", "index": 0}


def test_a_wrong_prismatic_step_is_found(tmp_path, capsys):
    src = (FIX / "forward_step_ref.py").read_text()
    planted = src.replace("+ 2 * np.cross(w_in, qd * e_z)", "+ np.cross(w_in, qd * e_z)")
    assert planted != src
    (tmp_path / "step.py").write_text(planted)
    code, rep = run(capsys, "forward-step", tmp_path / "step.py")
    assert code == 1
    assert rep["where"]["robot"] == "stanford-arm" and rep["where"]["link"] == 3
    assert "³v̇₃" in rep["message"]


def test_inertia_mistakes_get_a_hint(capsys):
    code, rep = run(capsys, "cuboid", FIX / "cuboid_planted_sign.py")
    assert code == 1 and "cuboid_inertia_corner" in rep["message"] and "minus sign" in rep["message"]
    code, rep = run(capsys, "steiner", FIX / "steiner_planted_slide.py")
    assert code == 1 and "outer product" in rep["message"]


@pytest.mark.parametrize(
    "exercise, file",
    [
        ("cuboid", "cuboid_inertia.py"),
        ("steiner", "steiner.py"),
        ("forward-step", "forward_step.py"),
        ("newton-euler", "newton_euler.py"),
    ],
)
def test_the_skeletons_are_not_solutions(capsys, exercise, file):
    code, rep = run(capsys, exercise, SKELETONS / file)
    assert code == 1 and "not implemented" in rep["message"]


def test_broken_files_are_reported(tmp_path, capsys):
    (tmp_path / "syntax.py").write_text("def steiner(:\n")
    code, rep = run(capsys, "steiner", tmp_path / "syntax.py")
    assert code == 1 and "importing the file failed" in rep["message"] and "SyntaxError" in rep["message"]
    (tmp_path / "other.py").write_text("def something_else(): pass\n")
    code, rep = run(capsys, "steiner", tmp_path / "other.py")
    assert code == 1 and "no function steiner()" in rep["message"]
    (tmp_path / "loop.py").write_text("def steiner(I_c, m, u_c):\n    while True:\n        pass\n")
    code = check.main(["steiner", str(tmp_path / "loop.py"), "--timeout", "1", "--json"])
    assert code == 1 and "did not finish" in json.loads(capsys.readouterr().out)["message"]
    assert check.main(["newton-euler", str(tmp_path / "missing.py")]) == 2
    assert check.main(["no-such-exercise", str(tmp_path / "other.py")]) == 2


def test_plain_report_and_seed(tmp_path, capsys):
    shutil.copy(FIX / "steiner_ref.py", tmp_path / "mine.py")
    assert check.main(["steiner", str(tmp_path / "mine.py"), "--seed", "3", "--cases", "4"]) == 0
    assert capsys.readouterr().out.startswith("PASS steiner: all 4 cases")
