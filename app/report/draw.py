"""Drawing on video frames for the comparison's videos: skeletons, error colours and text.

Everything here draws in place on BGR images ``[H,W,3]`` uint8 with OpenCV, at sub-pixel
precision (``shift`` = 4 fractional bits: a keypoint at x = 10.3 px is drawn there, not at
10), and costs well under a millisecond a frame at 1280x720 (measured by
``bench/report_video.py``). Sizes scale with the image (:class:`Sizes`), so what is readable
at 1280x720 stays readable at 480x270 and 1920x1080.

Text uses OpenCV 5's built-in font (``FONT_HERSHEY_SIMPLEX`` draws a proportional sans serif
with Unicode glyphs there: ``°`` and ``−`` print as they are).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from app.analysis.config import AnalysisConfig

#: The bones drawn between skeleton keypoints (DESIGN.md's names): the head on the neck, the
#: shoulder girdle, each arm to the hand, the trunk's sides and the pelvis, each leg to the toe.
BONES: tuple[tuple[str, str], ...] = (
    ("head", "neck"), ("neck", "l_shoulder"), ("neck", "r_shoulder"),
    ("l_shoulder", "l_elbow"), ("l_elbow", "l_wrist"), ("l_wrist", "l_hand"),
    ("r_shoulder", "r_elbow"), ("r_elbow", "r_wrist"), ("r_wrist", "r_hand"),
    ("l_shoulder", "l_hip"), ("r_shoulder", "r_hip"), ("l_hip", "r_hip"),
    ("l_hip", "l_knee"), ("l_knee", "l_ankle"), ("l_ankle", "l_toe"),
    ("r_hip", "r_knee"), ("r_knee", "r_ankle"), ("r_ankle", "r_toe"),
)

# Colours, BGR.
GREEN = (80, 200, 40)  #: |error| within the tolerance
AMBER = (0, 180, 255)  #: up to twice the tolerance
RED = (40, 40, 235)  #: beyond twice the tolerance
UNKNOWN = (170, 170, 170)  #: an angle not measured in this frame
NEUTRAL = (255, 255, 255)  #: a joint that is no angle's vertex; the observed bones
GHOST = (255, 70, 255)  #: the reference skeleton (magenta: far from water, skin and the RAG)
INK = (0, 0, 0)  #: outlines
PANEL = (30, 30, 30)  #: text backgrounds
GREY_TEXT = (190, 190, 190)

#: Error classes and their colours: 0 within the tolerance, 1 up to twice it, 2 beyond, 3
#: unknown (NaN).
CLASS_COLORS = np.array([GREEN, AMBER, RED, UNKNOWN], dtype=np.uint8)

FONT = cv2.FONT_HERSHEY_SIMPLEX
SHIFT = 4  # fractional bits of drawing coordinates
_ONE = 1 << SHIFT


@dataclass(frozen=True)
class Sizes:
    """Line widths and radii (px) for an image ``height`` px tall: bones ``bone``, the ghost's
    ``ghost``, joint discs ``joint`` (radius), outlines ``outline`` (extra width)."""

    bone: int
    ghost: int
    joint: int
    outline: int

    @classmethod
    def for_height(cls, height: int) -> Sizes:
        s = height / 720.0
        return cls(bone=max(1, round(3 * s)), ghost=max(2, round(7 * s)),
                   joint=max(3, round(7 * s)), outline=max(1, round(2 * s)))


def error_classes(error_deg: np.ndarray, tolerance_deg: np.ndarray) -> np.ndarray:
    """[...] int8 class of each error (degrees; any shape, broadcast against the tolerances):
    0 ``|e| <= tol``, 1 ``<= 2 tol``, 2 beyond, 3 unknown (NaN)."""
    e = np.abs(np.asarray(error_deg, dtype=float))
    tol = np.asarray(tolerance_deg, dtype=float)
    with np.errstate(invalid="ignore"):
        c = np.where(e <= tol, 0, np.where(e <= 2 * tol, 1, 2))
    return np.where(np.isfinite(e), c, 3).astype(np.int8)


@dataclass(frozen=True)
class Mark:
    """Where an angle's error shows on a skeleton: at the keypoint ``vertex`` (an index), or,
    for an angle without a single vertex, along the segment from the mean of the keypoints
    ``tail`` to the mean of ``head`` (indices)."""

    vertex: int | None = None
    tail: tuple[int, ...] = ()
    head: tuple[int, ...] = ()

    def segment(self, px: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(tail [2], head [2]) px of the segment, from a skeleton's pixels ``px [K,2]``."""
        return px[list(self.tail)].mean(axis=0), px[list(self.head)].mean(axis=0)


def angle_marks(config: AnalysisConfig, names: tuple[str, ...]) -> dict[str, Mark]:
    """Where each angle of ``config`` shows its error on a skeleton of keypoints ``names``.

    The vertex is the tail of the angle's ``to`` direction when that is one keypoint
    (analysis.yaml: ``l_elbow`` -> ``l_elbow``, ``l_shoulder`` -> ``l_shoulder``, ``l_hip`` ->
    ``l_hip``, ``l_knee`` -> ``l_knee``, ``l_ankle`` -> ``l_ankle``, ``head`` -> ``neck``);
    when the tail is a mean of keypoints (``trunk``: hip centre to shoulder centre) the ``to``
    segment is coloured instead. Angles naming keypoints the skeleton lacks are left out."""
    marks: dict[str, Mark] = {}
    for name, a in config.angles.items():
        tail, head = ([p] if isinstance(p, str) else list(p) for p in a.to)
        if not all(n in names for n in (*tail, *head)):
            continue
        if isinstance(a.to[0], str):
            marks[name] = Mark(vertex=names.index(a.to[0]))
        else:
            marks[name] = Mark(tail=tuple(names.index(n) for n in tail),
                               head=tuple(names.index(n) for n in head))
    return marks


def bone_index(names: tuple[str, ...]) -> np.ndarray:
    """[N,2] keypoint indices of the :data:`BONES` whose both ends are in ``names``."""
    return np.array([(names.index(a), names.index(b)) for a, b in BONES
                     if a in names and b in names], dtype=np.int64).reshape(-1, 2)


def _fixed(px: np.ndarray) -> np.ndarray:
    """Pixels [...,2] float -> int32 fixed point with :data:`SHIFT` fractional bits (NaN ->
    0; callers skip those)."""
    return np.rint(np.nan_to_num(np.asarray(px, dtype=float)) * _ONE).astype(np.int32)


def draw_bones(img: np.ndarray, px: np.ndarray, bones: np.ndarray, color, thickness: int,
               ok: np.ndarray | None = None) -> None:
    """Lines along ``bones [N,2]`` between pixels ``px [K,2]`` (skipping unknown ends and,
    given ``ok [K]`` bool, ends not ok)."""
    finite = np.isfinite(px).all(axis=1)
    if ok is not None:
        finite &= ok
    p = _fixed(px)
    for a, b in bones:
        if finite[a] and finite[b]:
            cv2.line(img, tuple(p[a]), tuple(p[b]), color, thickness, cv2.LINE_AA, SHIFT)


def draw_ghost(img: np.ndarray, px: np.ndarray, bones: np.ndarray, sizes: Sizes,
               color=GHOST, alpha: float = 0.55) -> None:
    """The reference skeleton ``px [K,2]`` as a translucent ghost: thick bones and discs in
    ``color`` blended at ``alpha`` over the image, in place. Only the skeleton's bounding box
    is blended (a whole 1280x720 frame costs ~2 ms, a swimmer's box a tenth of that)."""
    finite = np.isfinite(px).all(axis=1)
    if not finite.any():
        return
    h, w = img.shape[:2]
    pad = sizes.ghost + sizes.joint + 2
    lo = np.floor(px[finite].min(axis=0)).astype(int) - pad
    hi = np.ceil(px[finite].max(axis=0)).astype(int) + pad
    x0, y0 = max(0, lo[0]), max(0, lo[1])
    x1, y1 = min(w, hi[0]), min(h, hi[1])
    if x1 <= x0 or y1 <= y0:
        return
    roi = img[y0:y1, x0:x1]
    layer = roi.copy()
    local = px - np.array([x0, y0], float)
    draw_bones(layer, local, bones, color, sizes.ghost)
    p = _fixed(local)
    for k in np.flatnonzero(finite):
        cv2.circle(layer, tuple(p[k]), sizes.joint * _ONE, color, -1, cv2.LINE_AA, SHIFT)
    cv2.addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, dst=roi)


def draw_skeleton(img: np.ndarray, px: np.ndarray, bones: np.ndarray, sizes: Sizes,
                  joint_colors: np.ndarray, score: np.ndarray | None = None,
                  min_score: float = 0.3,
                  segments: list[tuple[np.ndarray, np.ndarray, tuple]] | None = None) -> None:
    """The observed skeleton ``px [K,2]``: white bones outlined in black, a disc per joint in
    ``joint_colors [K,3]`` BGR uint8. Keypoints scored below ``min_score`` (``score [K]``) are
    drawn as rings on thin bones: where the tracker was unsure (or, for rendered truth, where
    the keypoint was hidden). ``segments``: (tail px [2], head px [2], BGR) lines drawn over
    the bones (an angle without a single vertex, such as the trunk)."""
    finite = np.isfinite(px).all(axis=1)
    sure = finite if score is None else finite & (np.nan_to_num(score) >= min_score)
    thin = max(1, sizes.bone // 2)
    p = _fixed(px)
    for a, b in bones:
        if finite[a] and finite[b]:
            both = sure[a] and sure[b]
            t = sizes.bone if both else thin
            cv2.line(img, tuple(p[a]), tuple(p[b]), INK, t + 2 * sizes.outline, cv2.LINE_AA,
                     SHIFT)
            cv2.line(img, tuple(p[a]), tuple(p[b]), NEUTRAL, t, cv2.LINE_AA, SHIFT)
    for tail, head, color in segments or ():
        if np.isfinite(tail).all() and np.isfinite(head).all():
            q0, q1 = tuple(_fixed(tail)), tuple(_fixed(head))
            cv2.line(img, q0, q1, INK, sizes.bone + 2 * sizes.outline, cv2.LINE_AA, SHIFT)
            cv2.line(img, q0, q1, color, sizes.bone, cv2.LINE_AA, SHIFT)
    r = sizes.joint * _ONE
    for k in np.flatnonzero(finite):
        c = tuple(int(v) for v in joint_colors[k])
        centre = tuple(p[k])
        if sure[k]:
            cv2.circle(img, centre, r + sizes.outline * _ONE, INK, -1, cv2.LINE_AA, SHIFT)
            cv2.circle(img, centre, r, c, -1, cv2.LINE_AA, SHIFT)
        else:  # a ring as wide as half the disc, so its colour still reads
            ring = max(2, sizes.joint // 2)
            cv2.circle(img, centre, r, INK, ring + 2 * sizes.outline, cv2.LINE_AA, SHIFT)
            cv2.circle(img, centre, r, c, ring, cv2.LINE_AA, SHIFT)


def text_size(text: str, scale: float, thickness: int = 1) -> tuple[int, int]:
    """(width, cap height) px of ``text`` as :func:`put_text` draws it."""
    w = cv2.getTextSize(text, FONT, scale, thickness)[0][0]
    return w, cv2.getTextSize("H", FONT, scale, thickness)[0][1]


def put_text(img: np.ndarray, text: str, org: tuple[int, int], scale: float, color,
             thickness: int = 1, outline: int = 0) -> int:
    """Draw ``text`` with its baseline's left end at ``org`` (x, y) px, in OpenCV's default
    font at ``scale``, anti-aliased (``thickness`` 2 is bold); ``outline`` > 0 draws a black
    outline that many px wide first (readable on any background). Returns the x px where the
    text ends."""
    if outline:
        cv2.putText(img, text, org, FONT, scale, INK, thickness + 2 * outline, cv2.LINE_AA)
    cv2.putText(img, text, org, FONT, scale, color, thickness, cv2.LINE_AA)
    return org[0] + cv2.getTextSize(text, FONT, scale, thickness)[0][0]


def darken(img: np.ndarray, x0: int, y0: int, x1: int, y1: int, alpha: float = 0.6,
           color=PANEL) -> None:
    """Blend ``color`` at ``alpha`` over the rectangle [x0, x1) x [y0, y1) px, in place (a
    translucent panel behind text)."""
    h, w = img.shape[:2]
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(w, x1), min(h, y1)
    if x1 <= x0 or y1 <= y0:
        return
    roi = img[y0:y1, x0:x1]
    cv2.addWeighted(roi, 1.0 - alpha, np.full_like(roi, color), alpha, 0.0, dst=roi)
