"""pydantic models of what every HTTP route sends: declared as each route's ``response_model``, so
FastAPI validates every response against them (and OpenAPI at ``/docs`` shows them).

The JSON is ARCHITECTURE.md's HTTP API contract, extended never changed: the models list every field
sent today; ``extra="allow"`` keeps a field added later from being dropped silently, and
``tests/test_contracts.py`` fails on any field a model does not declare. Routes declare
``response_model_exclude_unset=True`` so that optional fields appear only where they are sent.
Errors are ``{"detail": string}`` (:class:`ErrorDetail`) for 404, 413, 422 and 429 alike.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field


class Out(BaseModel):
    """A response record: the declared fields validated, later additions passed through."""

    model_config = ConfigDict(extra="allow", populate_by_name=True)


class ErrorDetail(BaseModel):
    """Every error response: what was wrong, in one sentence."""

    detail: str


def errors(*codes: int) -> dict[int | str, dict[str, Any]]:
    """The ``responses`` of a route that can fail with these status codes."""
    text = {
        401: "this server needs the course key (course mode: enter it on /join)",
        403: "not allowed: the session's token is missing or wrong, or the lecturer key is needed",
        400: "the upload form cannot be read",
        404: "unknown robot, lesson, exercise or session",
        413: "request body too large",
        422: "the request or the state cannot be used (the message says which field and why)",
        429: "too many open sessions (of this server or of this client), or a derivation or export running",
    }
    # errors are JSON also where the route answers text (CSV, LaTeX, HTML exports)
    json = {"application/json": {"schema": {"$ref": "#/components/schemas/ErrorDetail"}}}
    return {c: {"model": ErrorDetail, "description": text[c], "content": json} for c in codes}


# --- robots -------------------------------------------------------------------------------------------


class JointInfo(Out):
    name: str
    type: Literal["revolute", "prismatic"]
    lower: float = Field(description="rad or m")
    upper: float = Field(description="rad or m")


class JointDetail(JointInfo):
    velocity: float | None = Field(None, description="velocity limit, rad/s or m/s")
    effort: float | None = Field(None, description="effort limit, N·m or N")


class RobotSummary(Out):
    id: str
    name: str
    dof: int
    source: Literal["dh", "urdf"]
    joints: list[JointInfo]
    names: dict[str, str] | None = Field(None, description="the robot's name per language (de, en)")


class ChainInfo(Out):
    """A URDF robot's chain: root → tip, joints locked at the given values."""

    root: str
    tip: str
    locked: dict[str, float]
    tips: list[str] | None = Field(None, description="a tree's leaf links, each a possible tip")


class CatalogEntry(Out):
    """A robot of example-robot-data offered on the start page (loaded on first use by its id)."""

    id: str
    name: str
    maker: str
    dof: int
    file: str


class DhRow(Out):
    """One standard-DH row (lecture frames): a_i, d_i in m; α_i and the θ offset in rad."""

    joint: Literal["revolute", "prismatic"]
    a: float
    alpha: float
    d: float
    theta: float = Field(
        description="offset added to the joint variable θ_i (rad); for prismatic joints the fixed θ_i"
    )


class LinkParameters(Out):
    """Link i: mass (kg), ⁱu_Ci (m, in frame {i}), ᶜⁱI (kg·m², about C_i, axes of frame {i})."""

    name: str
    mass: float
    u_c: list[float]
    inertia: list[list[float]]


class RobotDetail(RobotSummary):
    joints: list[JointDetail]
    poses: dict[str, list[float]]
    pose_names: dict[str, dict[str, str]] | None = Field(None, description="each pose's label per language")
    gravity: list[float] = Field(description="gravitational acceleration in frame {0}, m/s²")
    friction: list[float] = Field(description="diagonal of R")
    description: dict[str, str] | str | None = None
    frames: Literal["dh", "urdf-joint-axis"]
    notes: list[str] | None = None
    warnings: list[str] | None = None
    chain: ChainInfo | None = None
    links: list[LinkParameters] = Field(
        description="per link: mass, ⁱu_Ci, ᶜⁱI (the numbers to redo an example)"
    )
    dh: list[DhRow] | None = Field(None, description="the standard-DH table (DH robots only)")


# --- dynamics -----------------------------------------------------------------------------------------


class DynamicsResponse(Out):
    """τ = inertial + coriolis + gravity + friction + tool (N·m or N per joint); M(q)."""

    tau: list[float]
    inertial: list[float]
    coriolis: list[float]
    gravity: list[float]
    friction: list[float]
    tool: list[float]
    mass_matrix: list[list[float]]
    warnings: list[str] | None = Field(None, description="joints whose q lies outside their range")


#: a vector (3), a rotation matrix (3×3) or a number, SI units
Value = list[list[float]] | list[float] | float


class RneaStep(Out):
    pass_: Literal["forward", "backward"] = Field(alias="pass")
    index: int
    frame: int | None = None
    joint: str | None = None
    quantities: dict[str, Value]


class EquationValue(Out):
    symbol: str
    value: Value
    frame: int | str | None = None
    unit: str


class Equation(Out):
    """One equation of the recursion (docs/LAB_PROTOCOL.md, "Newton–Euler stepper")."""

    id: str
    pass_: Literal["forward", "backward"] = Field(alias="pass")
    index: int
    quantity: str
    joint: str | None = None
    latex: str
    latex_numbers: str
    inputs: list[EquationValue]
    result: EquationValue
    anchor: str
    anchor_world: list[float]
    vector_world: list[float]
    slide_note: dict[str, str] | None = None
    simplification: dict[str, str] | None = None


class RneaSummary(Out):
    tau_recursion: list[float]
    tau_pinocchio: list[float]
    difference: list[float]
    max_abs_difference: float


class RneaResponse(Out):
    tau: list[float]
    steps: list[RneaStep]
    units: dict[str, str]
    frames: Literal["dh", "urdf-joint-axis"]
    warnings: list[str] | None = Field(None, description="joints whose q lies outside their range")
    equations: list[Equation] | None = None
    summary: RneaSummary | None = None
    lecture_example: dict[str, Any] | None = None


class ForwardResponse(Out):
    qdd: list[float]
    warnings: list[str] | None = Field(None, description="joints whose q lies outside their range")


class LagrangeResponse(Out):
    tau: list[float]
    mass_matrix: list[list[float]]
    coriolis: list[float]
    gravity: list[float]
    latex: dict[str, str]
    coriolis_matrix: list[list[float]] | None = None
    e_kin: float | None = None
    e_pot: float | None = None
    sympy: dict[str, str] | None = None
    derivation_seconds: float | None = None


class MulAdd(Out):
    mul: int
    add: int


class LectureCounts(Out):
    newton_euler: MulAdd
    lagrange: MulAdd


class OpCountRow(Out):
    n: int
    newton_euler: MulAdd
    lagrange: MulAdd
    lecture: LectureCounts
    trig: dict[str, int] | None = None
    check: dict[str, float] | None = None
    seconds: dict[str, float] | None = None


# --- sessions -----------------------------------------------------------------------------------------


class Limits(Out):
    """The bounds the server enforces (app/dynamics/limits.py), SI units."""

    max_q: float
    dt_min: float
    dt_max: float
    speed_min: float
    speed_max: float
    max_qd: float
    max_qdd: float


class SessionInfo(Out):
    session: str
    #: the session's secret: required on its websocket (in ``ws``), its viewer (in ``viewer``) and DELETE
    token: str
    robot: RobotDetail
    viewer: str
    ws: str
    limits: Limits


class SceneSnapshot(Out):
    """The viewer's overlay state (for tests): ``connected``, then what the scene draws."""

    connected: bool


# --- lessons ------------------------------------------------------------------------------------------


class LessonSummary(Out):
    id: str
    title: dict[str, str]
    teaser: dict[str, str]
    order: int
    exercises: list[str]


class LessonView(Out):
    id: str
    lang: Literal["de", "en"]
    title: str
    teaser: str
    html: str
    figures: list[dict[str, Any]]
    exercises: list[str]


class ExerciseView(Out):
    """An exercise as the student sees it: prompt and fields (or options), no reference values."""

    id: str
    kind: str
    title: str
    prompt: str
    hints: int
    tolerance: float | None = None
    fields: list[dict[str, Any]] | None = None
    options: list[dict[str, Any]] | None = None
    multiple: bool | None = None


class CheckResult(Out):
    correct: bool
    status: str
    message: str
    fields: dict[str, Any]
    first_wrong: Any = None
    hints: list[str]
    solution: str | None = None
    stepper: Any = None
    reference: Any = None


class SymbolicPreview(Out):
    """A typed formula in LaTeX, as the lessons' parser reads it."""

    latex: str


class CuboidResponse(Out):
    I_corner: list[list[float]]
    I_center: list[list[float]]
    u_c: list[float]
    steiner_term: list[list[float]]
    steiner: list[list[float]]
    steiner_difference: float
    principal_corner: dict[str, Any]
    principal_center: dict[str, Any]
    products_corner: dict[str, float]
    ellipsoid: dict[str, Any]


class GeometryResponse(Out):
    robot: str
    q: list[float]
    origins: list[list[float]]
    axes: list[list[list[float]]]
    links: list[dict[str, Any]]


class MassMatrixResponse(Out):
    robot: str
    M: list[list[float]]
    eigenvalues: list[float]
    eigenvectors: list[list[float]]
    positive_definite: bool
    qd: list[float] | None = None
    e_kin: float | None = None


class WidgetOpCountRow(Out):
    n: int
    ne_mul: int
    ne_add: int
    lagrange_mul: int
    lagrange_add: int
    ratio_mul: float
    ratio_add: float


# --- trajectory ---------------------------------------------------------------------------------------


class TrajectoryPeak(Out):
    """Joint ``joint`` (1 … n): the signed τ of largest |τ| and its time; the effort limit."""

    joint: int
    tau: float = Field(description="N·m or N")
    t: float = Field(description="s")
    limit: float = Field(description="effort limit, N·m or N")
    ratio: float | None = Field(None, description="|τ| / limit")
    over: bool
    parts: dict[str, float] = Field(description="peak |part| per part over the motion, N·m or N")


class TrajectoryResponse(Out):
    """Per joint, per sample: ``q[i][k]`` is joint i+1 at ``t[k]``; SI units."""

    robot: str
    kind: Literal["cubic", "quintic", "sine"]
    duration: float
    t: list[float]
    q: list[list[float]]
    qd: list[list[float]]
    qdd: list[list[float]]
    tau: list[list[float]]
    inertial: list[list[float]]
    coriolis: list[list[float]]
    gravity: list[list[float]]
    friction: list[list[float]]
    peaks: list[TrajectoryPeak]
    warnings: list[str] | None = Field(None, description="joints whose motion leaves their range")
