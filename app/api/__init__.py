"""The thin HTTP layer: FastAPI routers, pydantic schemas, sessions, the viser proxy and the pages."""

from .app import create_app

__all__ = ["create_app"]
