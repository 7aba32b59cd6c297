"""The DualMotion web server: ``create_app(db, designs_path)`` and ``dualmotion serve``."""

from dualmotion.server.app import create_app

__all__ = ["create_app"]
