"""JSON responses through orjson (numpy arrays serialised directly; ~20× faster than the stdlib)."""

from __future__ import annotations

from typing import Any

import orjson
from fastapi.responses import JSONResponse

OPTIONS = orjson.OPT_SERIALIZE_NUMPY


def dumps(content: Any) -> bytes:
    return orjson.dumps(content, option=OPTIONS)


class JSON(JSONResponse):
    """The app's JSON response (a JSONResponse, so OpenAPI documents the route's model as JSON)."""

    def render(self, content: Any) -> bytes:
        return dumps(content)
