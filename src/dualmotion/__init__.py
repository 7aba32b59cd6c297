"""DualMotion: rough strokes in, character animation out.

Two stages, after Peng et al. (DualMotion: Global-to-Local Casual Motion
Design for Character Animations): a stroke on the ground retrieves the body's
motion from a motion-capture database; strokes relative to the body retrieve
what the head, a hand or a foot does, each candidate judged as it will move
once grafted onto that body; the limbs are grafted onto the body.

Layers, bottom up::

    io         read BVH and CMU ASF/AMC, write BVH and glTF
    motion     Skeleton, Motion, forward kinematics, resampling, profiles, the mannequin mesh
    database   windowed, precomputed trajectories on disk
    sketch     what the user draws with: cameras, orbits, strokes
    retrieval  exact top-k Fréchet search, the global and local queries
    compose    graft limb windows onto a body window, keep it on the floor
    retarget   move a motion onto another skeleton by roles
    evaluate   metrics and the simulated user study
    server     FastAPI app that serves the web page in ``web``
"""

from dualmotion import kernel_cache

# Before any kernel module is imported: numba reads its cache folder once.
kernel_cache.configure()

__version__ = "0.1.0"
