# How a swim is run (sim.swim): start, target, when it stops, feedback gains, recording. The
# style, cycle, breathing and drag model come from the style files, water.yaml and the command
# line. Every constant of a swim is here (validated by sim.swim.SwimSettings).

# Start: the pelvis at this pool-frame position (x from the start wall, y from the centre line),
# prone or supine as the style says, at rest at the surface.
start_m: [2.0, 0.0]
# The default target is straight down the lane, `distance` ahead of the start. Targets given by
# the user (--target X,Y) are relative to the start too: X ahead, Y to the left.
# A target must lie at least this far inside every wall of the pool.
target_wall_margin_m: 1.0

# --- What may be asked ------------------------------------------------------------------------
# Shortest swim: the reach radius plus `min_cycles` stroke cycles at `short_swim_speed_mps`, a
# documented speed floor (the reference strokes swim 0.7-1.4 m/s; a user's edit may be slower).
# Shorter targets would end before `min_cycles` cycles can be measured (the summary's speed and
# stroke rate) and are refused with this minimum. Front crawl (1.3 s): 1 + 2 x 1.3 x 0.6 = 2.6 m.
min_cycles: 2
short_swim_speed_mps: 0.6
# A cycle (--cycle or the style's own) must lie in this human range, seconds: elite sprinters
# stroke at ~0.9-1.0 s, breaststroke glides and slow swimmers up to ~3 s (60-20 cycles/min).
cycle_range_s: [0.6, 4.0]

# --- When a swim stops ------------------------------------------------------------------------
# The summary's `stop_reason` says which rule ended it: reached, missed, wall, flipped,
# time_limit (`stop_detail` says it in words).
# reached: the head comes within this radius of the target.
reach_radius_m: 1.0
# missed: the head strays farther than max_off_line_m from the line from the start to the target
# (a target more than join_deg off the lane's axis: max_off_line_turning_m until the swimmer, under way (after steering.identify_settle_s), first
# heads within join_deg of the line with the head within half of max_off_line_m of it: a target
# off the lane's axis needs a turn first, and from rest the swimmer pivots); or it passes the target (its distance along the line beyond the target's plus the reach radius); or,
# within `near_m` of the target and at least `miss_progress_m` closer than where it started (so
# the start from rest, which moves the head back, cannot trigger it), its distance has grown for
# `miss_after_s` since the closest approach.
max_off_line_m: 1.0
max_off_line_turning_m: 6.0
join_deg: 10
near_m: 3.0
miss_progress_m: 0.5
miss_after_s: 0.5
# wall: a keypoint (hands, head, feet) comes within this distance of a wall of the pool.
wall_margin_m: 0.05
# flipped: the pelvis rolls farther than this from its style's orientation (0 prone, 180 supine),
# degrees. The front crawl rolls ~50 degrees by design and the backstroke ~30.
flip_deg: {prone: 100, supine: 100}
# time_limit: a swim with a target stops after distance / this speed (it has failed to get
# there); a swim of --seconds stops then.
min_speed_mps: 0.25

# --- Balance (thesis 3.4.3, rollErr) ----------------------------------------------------------
# The pelvis' roll about the lane, off the style's (0 prone, 180 supine), turns the waist's
# rotation target by roll_gain * roll error (capped).
roll_gain: 1.0
max_roll_offset_deg: 30

# --- Steering (yawErr; docs/swimming.md "Steering") -----------------------------------------
steering:
  # The goal heading is the line's, turned back toward the line by atan(line_gain_per_m * the
  # head's distance from it), at most max_line_angle_deg.
  line_gain_per_m: 0.25
  max_line_angle_deg: 30
  # The asked turn rate (deg/s): heading_gain_per_s * heading error + heading_integral_per_s2 *
  # its integral (the heading: the pelvis' long axis averaged over one stroke cycle). The
  # integral takes out a style's own turning (the backstroke drifts ~0.7 deg/s clockwise).
  heading_gain_per_s: 0.5
  heading_integral_per_s2: 0.05
  # Steering patterns: joint offsets (degrees) added to every key-pose at full command. The waist
  # bends sideways (thesis: "lean" toward the target); the arms sweep wider on one side and
  # narrower on the other (thesis 5: crawl and backstroke swimmers "maintain the direction of
  # swim with the help of their hands"). Larger arm offsets roll the crawl and the butterfly over
  # (15 degrees, measured open-loop).
  patterns:
    waist: {waist_lateral: 12}
    arms: {l_shoulder_abduction: 8, r_shoulder_abduction: -8}
  # Which way and how fast each pattern turns the swimmer is measured before each swim (the
  # same bend turns the crawl clockwise and the butterfly counter-clockwise): short open-loop
  # swims from rest, one without steering (the style's own turn rate, taken out ahead) and two
  # per pattern, held at +1 and -1, the heading's slope fitted after identify_settle_s over
  # identify_measure_s. A swim that rolls beyond identify_max_roll_fraction of the flip limit
  # gives the slope measured until then, if at least identify_min_measure_s of it (held
  # open-loop, a strong pattern spins the swimmer until it rolls: the crawl with knees bent 40
  # turns 30 deg/s with the waist bent); a pattern whose swims roll sooner is tried at the next
  # of identify_scales (fractions of its offsets), then not used; so is one turning slower than
  # min_turn_rate_deg_s.
  identify_settle_s: 3.0
  identify_measure_s: 5.0
  identify_max_roll_fraction: 0.8
  identify_min_measure_s: 1.5
  identify_scales: [1.0, 0.5, 0.25]
  min_turn_rate_deg_s: 0.5
  # The same swims give each pattern's rate over every stroke cycle that starts before
  # identify_settle_s (the heading's change over the cycle: the stroke's own yaw cancels),
  # used in those cycles of the swim instead of the fitted rate: getting up to speed a pattern
  # can turn the swimmer the other way (the crawl with hips flexed 30: the waist -12 deg/s in
  # the second cycle, +4.5 fitted). The patterns are used in the order above, the next for
  # what the one before cannot give, except that one turning faster than a pattern ahead of it
  # by more than lead_deg_s times the places between them goes first: two patterns at full
  # command can cancel (that crawl: the waist at -1 turns it -6.5 deg/s, the arms at +1 -10.7,
  # both 0), but the breaststroke (waist -0.5, arms -1.3 deg/s) needs the waist first.
  lead_deg_s: 2.5
  # The steering starts this long after the start. From rest the swimmer pivots on its arms
  # (a command the measured rates call a left turn can turn it right), but a target off the
  # lane needs the turn early (measured: 0 overshoots the (10, 10) turn, 3 misses it).
  steer_from_s: 1.0

# Samples per second written to the Trajectory.
record_hz: 50
