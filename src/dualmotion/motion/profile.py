"""Skeleton profiles: which joint plays which role in a body.

DualMotion needs to know a few joints of any skeleton: the root, the head
chain, the two arm chains and the legs. :func:`detect_profile` finds them
for the rigs we meet (CMU ASF, CMU BVH conversions in Motionbuilder and
3dsMax naming, Bandai Namco, the iClone ``CC_Base_`` game rig, Mixamo's
``mixamorig:`` names, the Unreal mannequin's ``pelvis``, ``spine_01``,
``hand_l``) from a few name patterns and the hierarchy:

- by name: ``head`` (``head``), each side's ``hand`` (``hand|wrist``),
  ``ankle`` (``foot|ankle``) and ``toe`` (``toe|ball``, below the ankle);
  among the joints that match, the one nearest the root wins, so ``lwrist``
  beats ``lhand`` and ``LeftHand`` beats ``LeftHandIndex1``. Twist and share
  bones (helpers of game rigs) and Unreal's ``ik_`` bones never play a
  role. A namespace (``mixamorig:``) is not part of the name read.
- by hierarchy: ``elbow``, ``shoulder`` (upper arm) and ``clavicle`` are
  the hand's parent, grandparent and great-grandparent; ``knee`` and
  ``hip`` the ankle's parent and grandparent; ``root`` is where the legs
  and the head meet (``Hips`` for Bandai Namco, not the static
  ``joint_Root``); ``neck`` starts the head chain just above where the
  clavicles branch off.

Sides are read from the name: ``Left…``, ``L`` before a capital or ``_``,
lowercase ``l`` before a lowercase letter, a ``_L``/``L_`` token, or a
trailing ``_l`` (and likewise for right).

Any other skeleton needs a mapping, a JSON object from role to joint name,
where the roles given override detection and the rest are still detected::

    {"root": "Bip01 Pelvis", "neck": "Bip01 Neck", "head": "Bip01 Head",
     "left_clavicle": "Bip01 L Clavicle", "left_shoulder": "Bip01 L UpperArm",
     "left_elbow": "Bip01 L Forearm", "left_hand": "Bip01 L Hand", ...}

(3ds Max Biped names, whose spaced ``L`` no side pattern reads).

``dualmotion/motion/profiles/cmu-asf.json`` is a complete example.
"""

from __future__ import annotations

import itertools
import json
import re
from dataclasses import dataclass, fields
from pathlib import Path

from dualmotion.errors import ProfileError
from dualmotion.motion.skeleton import Skeleton

ARM = ("clavicle", "shoulder", "elbow", "hand")
LEG = ("hip", "knee", "ankle", "toe")
# The limbs a local stage replaces, in the order databases store their paths: the role where
# each one's chain starts, and the role whose path the user draws (a foot is drawn at its ankle).
LIMB_CHAIN_STARTS = {"head": "neck", "left_hand": "left_clavicle", "right_hand": "right_clavicle",
                     "left_foot": "left_hip", "right_foot": "right_hip"}
LIMB_ENDS = {"head": "head", "left_hand": "left_hand", "right_hand": "right_hand",
             "left_foot": "left_ankle", "right_foot": "right_ankle"}
LIMBS = tuple(LIMB_CHAIN_STARTS)

SIDE_PATTERNS = {
    "left": re.compile(r"^(Left|L(?=[A-Z_])|l(?=[a-z]))|(^|_)L(_|$)|_l$"),
    "right": re.compile(r"^(Right|R(?=[A-Z_])|r(?=[a-z]))|(^|_)R(_|$)|_r$"),
}
NAME_PATTERNS = {
    "head": re.compile("head", re.I),
    "hand": re.compile("hand|wrist", re.I),
    "ankle": re.compile("foot|ankle", re.I),
    "toe": re.compile("toe|ball", re.I),
}
HELPER = re.compile("twist|share|^ik_", re.I)
NAMESPACE = re.compile(r"^.*:")  # mixamorig:LeftHand reads as LeftHand
# Each role lies strictly below the one before it in the hierarchy.
CHAINS = (("root", "neck", "head"),) + tuple(
    ("root",) + tuple(f"{side}_{role}" for role in part) for side in SIDE_PATTERNS for part in (ARM, LEG))


@dataclass(frozen=True, eq=False)
class SkeletonProfile:
    """The joint index of every role of one skeleton.

    >>> profile = detect_profile(motion.skeleton)                    # doctest: +SKIP
    >>> motion.skeleton.names[profile.left_hand]                     # doctest: +SKIP
    'lwrist'
    >>> profile.chain("left_hand")  # the joints a left-hand window replaces  # doctest: +SKIP
    [17, 18, 19, 20, 21, 22, 23]
    """

    skeleton: Skeleton
    root: int
    neck: int
    head: int
    left_clavicle: int
    left_shoulder: int
    left_elbow: int
    left_hand: int
    right_clavicle: int
    right_shoulder: int
    right_elbow: int
    right_hand: int
    left_hip: int
    left_knee: int
    left_ankle: int
    left_toe: int
    right_hip: int
    right_knee: int
    right_ankle: int
    right_toe: int

    def joint(self, role: str) -> int:
        """Index of the joint playing ``role`` (one of :data:`ROLES`)."""
        if role not in ROLES:
            raise ProfileError(f"unknown role {role!r}; roles are {', '.join(ROLES)}")
        return getattr(self, role)

    def names(self) -> dict[str, str]:
        """Role -> joint name: the mapping-file form of this profile."""
        return {role: self.skeleton.names[self.joint(role)] for role in ROLES}

    def chain(self, limb: str) -> list[int]:
        """Joint indices a ``limb`` window replaces: ``head`` (the neck and
        everything below it), ``left_hand`` or ``right_hand`` (the clavicle and
        everything below it), ``left_foot`` or ``right_foot`` (the hip, that is
        the thigh, and everything below it), in skeleton order."""
        return self.skeleton.descendants(self.joint(LIMB_CHAIN_STARTS[_limb(limb)]))

    def end(self, limb: str) -> int:
        """Index of the joint whose path stands for ``limb``: the head, a hand, or a foot's ankle."""
        return self.joint(LIMB_ENDS[_limb(limb)])

    def chain_roles(self, limb: str) -> tuple[tuple[str | None, int], ...]:
        """What grafting by roles compares: for each joint of ``chain(limb)``, its role (None
        for joints no role names, such as fingers) and its parent's position in the chain
        (-1 for the chain's first joint). Two skeletons whose chains have equal roles can
        take each other's local rotations joint for joint."""
        chain = self.chain(limb)
        role_of = {self.joint(role): role for role in ROLES}
        parents = self.skeleton.parents
        return tuple((role_of.get(j), chain.index(parents[j]) if parents[j] in chain else -1) for j in chain)


ROLES = tuple(f.name for f in fields(SkeletonProfile))[1:]
MAPPING_HELP = (
    "give the missing roles in a JSON mapping file from role to joint name, for example "
    '{"root": "Hips", "neck": "Neck", "head": "Head", "left_clavicle": "LeftShoulder", ...} '
    f"(roles: {', '.join(ROLES)}; see dualmotion/motion/profiles/cmu-asf.json), "
    "and pass it with --mapping FILE"
)


def _limb(limb: str) -> str:
    if limb not in LIMB_CHAIN_STARTS:
        raise ProfileError(f"unknown limb {limb!r}; limbs are {', '.join(LIMBS)}")
    return limb


def detect_profile(skeleton: Skeleton, mapping: dict[str, str] | None = None) -> SkeletonProfile:
    """The profile of ``skeleton``: roles in ``mapping`` (role -> joint name)
    as given, every other role detected (see the module docstring).

    Raises :class:`ProfileError` listing every role that could not be found,
    or every way a mapping contradicts the hierarchy.

    >>> detect_profile(read_bvh("02_01.bvh.gz").skeleton).names()["neck"]      # doctest: +SKIP
    'Neck'
    >>> detect_profile(skeleton, {"left_hand": "wrist_L", "right_hand": "wrist_R"})  # doctest: +SKIP
    """
    roles = _mapped_roles(skeleton, mapping or {})
    problems: list[str] = []
    named = [("head", None)] + [(r, s) for s in SIDE_PATTERNS for r in ("hand", "ankle")]
    for role, side in named:
        key = role if side is None else f"{side}_{role}"
        if key not in roles:
            found = _topmost(skeleton, NAME_PATTERNS[role], side, range(len(skeleton)), key, problems)
            if found is not None:
                roles[key] = found
    for side in SIDE_PATTERNS:
        _walk_up(skeleton, roles, f"{side}_hand", [f"{side}_elbow", f"{side}_shoulder", f"{side}_clavicle"])
        _walk_up(skeleton, roles, f"{side}_ankle", [f"{side}_knee", f"{side}_hip"])
        toe, ankle = f"{side}_toe", f"{side}_ankle"
        if toe not in roles and ankle in roles:
            below = skeleton.descendants(roles[ankle])[1:]
            found = _topmost(skeleton, NAME_PATTERNS["toe"], side, below, toe, problems)
            if found is not None:
                roles[toe] = found
    if "root" not in roles and {"left_hip", "right_hip", "head"} <= roles.keys():
        roles["root"] = _common_ancestor(skeleton, [roles["left_hip"], roles["right_hip"], roles["head"]])
    if "neck" not in roles and {"left_clavicle", "right_clavicle", "head"} <= roles.keys():
        branch = _common_ancestor(skeleton, [roles["left_clavicle"], roles["right_clavicle"], roles["head"]])
        path = _ancestors(skeleton, roles["head"])
        if branch in path[1:]:
            roles["neck"] = path[path.index(branch) - 1]
    missing = [r for r in ROLES if r not in roles]
    if missing:
        problems.insert(0, f"roles not found: {', '.join(missing)}")
        raise ProfileError(f"{'; '.join(problems)}; {MAPPING_HELP}")
    profile = SkeletonProfile(skeleton, **{r: roles[r] for r in ROLES})
    _check(profile)
    return profile


def read_mapping(path: str | Path) -> dict[str, str]:
    """The role -> joint name mapping in a JSON file (format in the module docstring).

    >>> read_mapping("my-rig.json")["left_hand"]  # doctest: +SKIP
    'hand_l'
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise ProfileError(f"{path}: cannot read mapping file ({error.strerror})") from None
    try:
        mapping = json.loads(text)
    except json.JSONDecodeError as error:
        raise ProfileError(f"{path}:{error.lineno}: not JSON ({error.msg}); {MAPPING_HELP}") from None
    if not isinstance(mapping, dict) or not all(isinstance(v, str) for v in mapping.values()):
        raise ProfileError(f"{path}:1: a mapping is a JSON object from role to joint name; {MAPPING_HELP}")
    return mapping


def _mapped_roles(skeleton: Skeleton, mapping: dict[str, str]) -> dict[str, int]:
    unknown_roles = [r for r in mapping if r not in ROLES]
    unknown_joints = [f"{r}: {n!r}" for r, n in mapping.items() if r in ROLES and n not in skeleton.names]
    problems = []
    if unknown_roles:
        problems.append(f"unknown roles {', '.join(map(repr, unknown_roles))} (roles are {', '.join(ROLES)})")
    if unknown_joints:
        problems.append(f"no such joints ({'; '.join(unknown_joints)}) in a skeleton of {', '.join(skeleton.names)}")
    if problems:
        raise ProfileError(f"bad mapping: {'; '.join(problems)}")
    return {role: skeleton.index(name) for role, name in mapping.items()}


def _topmost(skeleton: Skeleton, pattern: re.Pattern, side: str | None, candidates, role: str,
             problems: list[str]) -> int | None:
    """The matching joint nearest the root, or None (noting why in ``problems``)."""
    names = [NAMESPACE.sub("", name) for name in skeleton.names]
    matches = {j for j in candidates
               if pattern.search(names[j]) and not HELPER.search(names[j])
               and (side is None or SIDE_PATTERNS[side].search(names[j]))}
    top = [j for j in sorted(matches) if not matches.intersection(_ancestors(skeleton, j)[1:])]
    if len(top) > 1:
        problems.append(f"{role} is ambiguous ({', '.join(skeleton.names[j] for j in top)})")
        return None
    return top[0] if top else None


def _walk_up(skeleton: Skeleton, roles: dict[str, int], start: str, above: list[str]) -> None:
    """Fill the roles in ``above`` not yet known with the successive non-helper ancestors of ``start``."""
    joint = roles.get(start)
    for role in above:
        if joint is None:
            return
        if role not in roles:
            parent = _parent(skeleton, joint)
            if parent < 0:
                return
            roles[role] = parent
        joint = roles[role]


def _parent(skeleton: Skeleton, joint: int) -> int:
    joint = int(skeleton.parents[joint])
    while joint >= 0 and HELPER.search(NAMESPACE.sub("", skeleton.names[joint])):
        joint = int(skeleton.parents[joint])
    return joint


def _ancestors(skeleton: Skeleton, joint: int) -> list[int]:
    """``joint``, its parent, ... up to the root."""
    path = []
    while joint >= 0:
        path.append(joint)
        joint = int(skeleton.parents[joint])
    return path


def _common_ancestor(skeleton: Skeleton, joints: list[int]) -> int:
    shared = set(_ancestors(skeleton, joints[0]))
    for j in joints[1:]:
        shared &= set(_ancestors(skeleton, j))
    return max(shared)  # parents come before children, so the deepest has the largest index


def _check(profile: SkeletonProfile) -> None:
    """Raise ProfileError listing every way the roles contradict the hierarchy."""
    s, names = profile.skeleton, profile.names()
    problems = []
    for chain in CHAINS:
        for upper, lower in zip(chain, chain[1:]):
            if profile.joint(upper) not in _ancestors(s, profile.joint(lower))[1:]:
                problems.append(f"{lower} {names[lower]!r} is not below {upper} {names[upper]!r}")
    limbs = {limb: set(profile.chain(limb)) for limb in LIMBS}
    for a, b in itertools.combinations(LIMBS, 2):
        if limbs[a] & limbs[b]:
            shared = ", ".join(s.names[j] for j in sorted(limbs[a] & limbs[b]))
            problems.append(f"the {a} and {b} chains overlap (at {shared})")
    if problems:
        raise ProfileError(f"inconsistent profile: {'; '.join(problems)}")
