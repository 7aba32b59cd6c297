"""Windowed motion databases: build them, store them in one memory-mapped file,
and open the one shipped with DualMotion.

>>> from dualmotion.database import Database
>>> db = Database.open_default()  # doctest: +SKIP
"""

from dualmotion.database.database import LIMBS, Clip, Database, open_database

__all__ = ["LIMBS", "Clip", "Database", "open_database"]
