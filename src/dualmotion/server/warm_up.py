"""Build what the first queries read while the server waits for them.

Every index a query reads is built on first use and kept with the
database: the global stage's two (screen and ground), and per limb the
body-free index and the chain's joint frames of every database frame that
local queries about a design start from (tens of milliseconds each, a few
hundred in all). ``dualmotion serve`` builds them in a background thread as
it starts, so that a person's first stroke of each kind is as fast as the
ones after it.

>>> threading.Thread(target=warm_up, args=(db,), daemon=True).start()  # doctest: +SKIP
"""

from __future__ import annotations

from dualmotion.compose.design import Design
from dualmotion.database import LIMBS, Database
from dualmotion.retrieval.grafted import grafted_candidates
from dualmotion.retrieval.index import global_candidates, ground_candidates, limb_candidates
from dualmotion.server.rest_pose import rest_window


def warm_up(db: Database) -> None:
    """Build the global indexes, and each limb's body-free index and chain frames (for the rest pose's body)."""
    global_candidates(db)
    ground_candidates(db)
    body = Design(db.window_ids[rest_window(db)])
    for limb in LIMBS:
        limb_candidates(db, limb)
        grafted_candidates(db, body, limb)
