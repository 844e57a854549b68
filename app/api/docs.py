"""``/docs``: Swagger UI for the OpenAPI schema, from the vendored files in ``static/vendor/swagger-ui/``
(FastAPI's default page loads them from a CDN and is blank offline). ReDoc is not offered."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import HTMLResponse

VENDOR = "/static/vendor/swagger-ui"

router = APIRouter()


@router.get("/docs", include_in_schema=False)
def swagger_ui(request: Request) -> HTMLResponse:
    """The API documentation page; every URL it references is served by this app."""
    app = request.app
    return get_swagger_ui_html(
        openapi_url=app.openapi_url,
        title=f"{app.title} – API",
        swagger_js_url=f"{VENDOR}/swagger-ui-bundle.js",
        swagger_css_url=f"{VENDOR}/swagger-ui.css",
        swagger_favicon_url="/static/img/favicon.svg",
        swagger_ui_parameters={"validatorUrl": None},
    )
