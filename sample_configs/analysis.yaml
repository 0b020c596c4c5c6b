# The comparison's joint angles and tolerances (app/analysis; docs/analysis.md has the figure).
#
# Every angle is measured the same way on the observed track and on the reference projected
# through the same camera, in the swimmer's frame of the image: x' the swimming direction (the
# image is mirrored when the swimmer swims right to left), y' up (out of the water). An angle is
# the signed rotation (counter-clockwise positive, in that frame) from the direction `from` to
# the direction `to`, each given as two points [tail, head]; a point is a keypoint name or a
# list of names (their mean: the hip centre is [l_hip, r_hip]); `from: water` is the water
# line, pointing forward. Then:
#   sign      +1 or -1, so that the angle grows in the direction its name says;
#   body      true: the sign also flips for supine styles (backstroke), so that a flexion is
#             positive whichever way the swimmer faces; false: tied to the water (trunk incline);
#   offset_deg added after the sign (the ankle's neutral foot is 90 degrees to the shank);
#   range_deg [lo, lo + 360): where the wrapped angle is reported. A swimming arm turns through
#             the full circle every cycle, so any range has a cut: put it where the limb spends
#             least time. Differences are always wrapped to (-180, 180], and a time series is
#             unwrapped, so no angle ever jumps by 360.
#   tolerance_deg how far from the reference an angle may be before it counts as a departure;
#   label, words: how a coach reads it: "Left elbow 38 deg straighter than the reference",
#             `positive` for an observed angle above the reference's, `negative` below;
#             by_magnitude: compare sizes, whichever the sign (an elbow bent either way is bent).
# Names: `l_` and `r_` angles use the swimmer's own left and right keypoints; nothing is
# swapped by the view.
fault:
  # A fault is a difference beyond the tolerance, the same way, in at least this share of the
  # cycles, and in at least min_cycles of them (one cycle is a slip, not a habit).
  min_cycle_share: 0.5
  min_cycles: 2
  # An angle whose plane (spanned by its two directions, on the placed reference) makes more
  # than this with the image plane cannot be measured from this view: it is marked, not judged.
  max_plane_tilt_deg: 60

# Footage of another stroke than the style asked for gets a warning naming it
# (app/analysis/stroke_kind.py) when the arms' timing differs from the reference's: the lag is
# the share of the cycle from the left arm's end of the backward sweep to the right's (0
# together, 0.5 alternating), measured on the observed swimmer and on the reference through the
# same camera (the shipped styles: crawl 0.43-0.50, backstroke 0.42-0.50, butterfly 0.00-0.14,
# breaststroke 0.00).
style_check:
  together_lag: 0.15
  apart_lag: 0.35

angles:
  l_shoulder:  # flexion: 0 arm along the trunk toward the feet, 90 arm pointing down to the
    # chest side (prone: toward the pool floor), 180 overhead, negative over the back
    from: [[l_shoulder, r_shoulder], [l_hip, r_hip]]
    to: [l_shoulder, l_elbow]
    sign: 1
    body: true
    range_deg: [-90, 270]
    tolerance_deg: 20
    label: Left shoulder
    words: {positive: further forward, negative: further back}
  r_shoulder:
    arm: r  # cut into phases by the right arm's own events
    from: [[l_shoulder, r_shoulder], [l_hip, r_hip]]
    to: [r_shoulder, r_elbow]
    sign: 1
    body: true
    range_deg: [-90, 270]
    tolerance_deg: 20
    label: Right shoulder
    words: {positive: further forward, negative: further back}
  l_elbow:  # bend: 0 straight; positive the way anatomical flexion bends it in the body's
    # sagittal plane (arm at the side: forearm to the chest side; arm overhead: toward the
    # back). A high-elbow catch, the humerus turned inward, bends it the other way as seen
    # from the side: negative
    from: [l_shoulder, l_elbow]
    to: [l_elbow, l_wrist]
    sign: 1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 20
    label: Left elbow
    words: {positive: more bent, negative: straighter}
    by_magnitude: true
  r_elbow:
    arm: r  # cut into phases by the right arm's own events
    from: [r_shoulder, r_elbow]
    to: [r_elbow, r_wrist]
    sign: 1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 20
    label: Right elbow
    words: {positive: more bent, negative: straighter}
    by_magnitude: true
  l_hip:  # flexion: 0 thigh in line with the trunk, positive thigh toward the chest side
    from: [[l_shoulder, r_shoulder], [l_hip, r_hip]]
    to: [l_hip, l_knee]
    sign: 1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 15
    label: Left hip
    words: {positive: more flexed, negative: more extended}
  r_hip:
    from: [[l_shoulder, r_shoulder], [l_hip, r_hip]]
    to: [r_hip, r_knee]
    sign: 1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 15
    label: Right hip
    words: {positive: more flexed, negative: more extended}
  l_knee:  # flexion: 0 straight, positive heel toward the back of the thigh
    from: [l_hip, l_knee]
    to: [l_knee, l_ankle]
    sign: -1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 15
    label: Left knee
    words: {positive: more bent, negative: straighter}
  r_knee:
    from: [r_hip, r_knee]
    to: [r_knee, r_ankle]
    sign: -1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 15
    label: Right knee
    words: {positive: more bent, negative: straighter}
  l_ankle:  # plantarflexion: 0 foot at right angles to the shank, positive toes pointed
    from: [l_knee, l_ankle]
    to: [l_ankle, l_toe]
    sign: -1
    body: true
    offset_deg: 90
    range_deg: [-180, 180]
    tolerance_deg: 20
    label: Left ankle
    words: {positive: more pointed, negative: less pointed}
  r_ankle:
    from: [r_knee, r_ankle]
    to: [r_ankle, r_toe]
    sign: -1
    body: true
    offset_deg: 90
    range_deg: [-180, 180]
    tolerance_deg: 20
    label: Right ankle
    words: {positive: more pointed, negative: less pointed}
  trunk:  # incline against the water line: positive shoulders higher than hips
    from: water
    to: [[l_hip, r_hip], [l_shoulder, r_shoulder]]
    sign: 1
    body: false
    range_deg: [-180, 180]
    tolerance_deg: 10  # the clean simulated crawl varies by up to 8 from cycle to cycle
    label: Trunk
    words: {positive: more inclined (shoulders higher), negative: flatter (shoulders lower)}
  head:  # against the trunk: 0 in line, positive lifted toward the back (prone: head up)
    from: [[l_hip, r_hip], [l_shoulder, r_shoulder]]
    to: [neck, head]
    sign: 1
    body: true
    range_deg: [-180, 180]
    tolerance_deg: 12
    label: Head
    words: {positive: lifted more, negative: tucked more}
