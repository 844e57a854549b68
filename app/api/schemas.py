"""pydantic models of the HTTP API's request bodies (responses: :mod:`app.api.responses`)."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field

Vec = Annotated[list[float], Field(max_length=64)]
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class ToolLoad(BaseModel):
    """f_N, n_N: force (N) and moment (N·m) the robot exerts on its environment at frame {n}, in {n}."""

    model_config = ConfigDict(extra="forbid")
    force: Vec3 = [0.0, 0.0, 0.0]
    moment: Vec3 = [0.0, 0.0, 0.0]


class StateRequest(BaseModel):
    """A joint state (SI: rad, m, rad/s, …) and options; gravity in the base frame, m/s²."""

    model_config = ConfigDict(extra="forbid")
    q: Vec
    qd: Vec
    qdd: Vec
    gravity: Vec3 | None = Field(None, description="gravitational acceleration in frame {0}, m/s²")
    friction: Vec | None = Field(None, description="diagonal of R (viscous friction)")
    tool_load: ToolLoad | None = None


class ForwardRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    q: Vec
    qd: Vec
    tau: Vec
    gravity: Vec3 | None = None
    friction: Vec | None = None


class RobotCreate(BaseModel):
    """Exactly one of: URDF text, or a DH table (see robots/lecture-2link/robot.toml for the keys)."""

    model_config = ConfigDict(extra="forbid")
    urdf: Annotated[str, Field(max_length=2_000_000)] | None = None
    dh: dict[str, Any] | None = Field(
        None,
        description=(
            "a standard-DH table {name?, gravity?, motor?, links: [...], poses?}; each link: joint "
            "(revolute|prismatic) or sigma (0|1), a, alpha (or alpha_deg), d, theta (or theta_deg), offset "
            "(m, rad), lower/upper or qlim, velocity, effort, mass or m (kg), com or r (m, in {i}), "
            "inertia or "
            "I about the centre of mass (kg·m²: 3×3, Ixx Iyy Izz, or Corke's Ixx Iyy Izz Ixy Iyz Ixz), "
            "massless, friction (R_ii), motor {Jm, G, B, Tc} or Corke's Jm, G, B, Tc on the link "
            "(reflected inertia Jm·G² and viscous B·G² are used; Coulomb Tc is not modelled); see "
            "app/dynamics/dh.py"
        ),
    )
    tip: Annotated[str, Field(max_length=200)] | None = Field(
        None, description="URDF: the tip link of the chain (default: a tool-named link or the longest chain)"
    )
    locked: Annotated[dict[str, float], Field(max_length=200)] | None = Field(
        None, description="URDF: joints to lock and their values (rad or m); joints off the chain lock at 0"
    )


class SessionCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")
    robot: Annotated[str, Field(max_length=100)]
