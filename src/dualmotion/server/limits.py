"""Request body size limits, enforced before a body is parsed.

A body larger than its route's limit is refused with 413 as soon as its
declared ``Content-Length`` or the bytes received so far exceed the limit,
so an oversized or endless upload never fills memory.
"""

from __future__ import annotations

import re

from fastapi import HTTPException
from starlette.formparsers import MultiPartParser
from starlette.responses import JSONResponse
from starlette.types import ASGIApp, Message, Receive, Scope, Send

MB = 1024 * 1024
# A motion file: CMU's longest clips are a few MB of BVH text, less gzipped.
UPLOAD_LIMIT = 16 * MB
# A JSON request: the page's design states are tens of kB; this leaves room
# for four strokes at the 10,000-point limit (about 1.5 MB).
JSON_LIMIT = 4 * MB
# What multipart framing adds around an uploaded file.
MULTIPART_SLACK = 64 * 1024
# A reference to show, or one to keep with a design; a target skeleton to export a design onto.
UPLOAD_PATH = re.compile(r"/api(/designs/\d+)?/reference|/api/designs/\d+/export\.bvh")
# Starlette spools an uploaded file past 1 MB to a temporary file on disk;
# uploads are parsed in memory, so keep any allowed one there.
MultiPartParser.spool_max_size = UPLOAD_LIMIT + MULTIPART_SLACK


def too_large(limit: int) -> str:
    return f"request body is larger than the limit of {limit // MB} MB"


class BodyLimit:
    """ASGI middleware: 413 for bodies over :data:`JSON_LIMIT` (uploads: :data:`UPLOAD_LIMIT`)."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        upload = UPLOAD_PATH.fullmatch(scope["path"]) is not None
        limit = UPLOAD_LIMIT if upload else JSON_LIMIT
        allowed = limit + MULTIPART_SLACK if upload else limit
        declared = dict(scope["headers"]).get(b"content-length", b"")
        if declared.isdigit() and int(declared) > allowed:
            await JSONResponse({"detail": too_large(limit)}, status_code=413)(scope, receive, send)
            return
        received = 0

        async def counted() -> Message:
            nonlocal received
            message = await receive()
            received += len(message.get("body", b""))
            if received > allowed:
                # Raised inside the endpoint's body parsing, so FastAPI answers it as a 413.
                raise HTTPException(413, too_large(limit))
            return message

        await self.app(scope, counted, send)
