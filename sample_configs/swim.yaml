# How a swim is run (sim.swim): start, target, feedback gains, recording. The style, cycle,
# breathing and drag model come from the style files, water.yaml and the command line.

# Start: the pelvis at this pool-frame position (x from the start wall, y from the centre line),
# prone or supine as the style says, at rest at the surface.
start_m: [2.0, 0.0]
# The default target is straight down the lane, `distance` ahead of the start. Targets given by
# the user (--target X,Y) are relative to the start too: X ahead, Y to the left.
# The target is reached when the head comes within this radius of it; a swim that passes it
# farther away stops half a second after its closest approach, not reached.
reach_radius_m: 1.0
# A swim without target time stops after distance / this speed (it has failed to get there).
min_speed_mps: 0.25

# Balance (thesis 3.4.3, rollErr): the pelvis' roll about the lane, off the style's (0 prone,
# 180 supine), turns the waist's rotation target by roll_gain * roll error (capped).
roll_gain: 1.0
max_roll_offset_deg: 30
# Steering (yawErr): the swimmer follows the line from the start to the target. Its goal
# heading is the line's, turned back toward the line by atan(line_gain_per_m * the head's
# distance from it); the angle from the pelvis' heading to that goal bends the waist sideways by
# -yaw_gain * yaw error (joint angle; the sign is measured, see sim/control.py), capped. Larger caps turn faster
# and roll the swimmer over (measured: 15 degrees flips the front crawl in a 45-degree turn).
yaw_gain: 3.0
line_gain_per_m: 1.5
max_yaw_offset_deg: 12

# Samples per second written to the Trajectory.
record_hz: 50
