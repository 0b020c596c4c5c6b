"""Who may use the server: on a loopback address anyone on this machine; on any other address
only a request carrying the token (``Authorization: Bearer T``, ``X-Strokelab-Token: T``, the
``strokelab_token`` cookie, or ``?token=T`` once: a page opened from the link the server
prints, which then sets the cookie)."""

from __future__ import annotations

import hmac
import ipaddress
import secrets

from starlette.middleware.base import BaseHTTPMiddleware
from starlette.requests import Request
from starlette.responses import JSONResponse, RedirectResponse

COOKIE = "strokelab_token"


def is_loopback(host: str) -> bool:
    """True for ``127.0.0.1``, ``::1``, ``localhost`` and the rest of 127.0.0.0/8."""
    if host in ("localhost", "localhost.localdomain"):
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def new_token() -> str:
    return secrets.token_urlsafe(24)


def request_token(request: Request) -> str | None:
    auth = request.headers.get("authorization", "")
    if auth.lower().startswith("bearer "):
        return auth[7:].strip()
    return (request.headers.get("x-strokelab-token") or request.cookies.get(COOKIE)
            or request.query_params.get("token"))


class TokenMiddleware(BaseHTTPMiddleware):
    """Refuses (401) every request without the right token."""

    def __init__(self, app, token: str):
        super().__init__(app)
        self.token = token

    async def dispatch(self, request: Request, call_next):
        given = request_token(request)
        if given is None or not hmac.compare_digest(given.encode(), self.token.encode()):
            return JSONResponse(
                {"detail": "this server needs its access token: open the link `strokelab "
                           "serve` printed (with ?token=...), or send the header "
                           "'Authorization: Bearer TOKEN'"}, status_code=401,
                headers={"WWW-Authenticate": "Bearer"})
        if request.query_params.get("token") and request.method == "GET" and \
                not request.url.path.startswith("/api/"):
            # a page opened from the printed link: keep the token in a cookie, drop it from
            # the address bar (and from the history)
            query = [(k, v) for k, v in request.query_params.multi_items() if k != "token"]
            url = request.url.replace_query_params(**dict(query)) if query else \
                request.url.remove_query_params("token")
            resp = RedirectResponse(str(url), status_code=303)
            resp.set_cookie(COOKIE, self.token, httponly=True, samesite="strict")
            return resp
        response = await call_next(request)
        if request.cookies.get(COOKIE) != self.token and request.query_params.get("token"):
            response.set_cookie(COOKIE, self.token, httponly=True, samesite="strict")
        return response
