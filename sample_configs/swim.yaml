# How a swim is run (sim.swim): start, target, feedback gains, recording. The style, cycle,
# breathing and drag model come from the style files, water.yaml and the command line.

# Start: the pelvis at this pool-frame position (x from the start wall, y from the centre line),
# prone or supine as the style says, at rest at the surface.
start_m: [2.0, 0.0]
# The default target is straight down the lane, `distance` ahead of the start. Targets given by
# the user (--target X,Y) are relative to the start too: X ahead, Y to the left.
# The target counts as reached when the head comes within this radius of it, or passes it.
reach_radius_m: 0.5
# A swim without target time stops after distance / this speed (it has failed to get there).
min_speed_mps: 0.25

# Balance (thesis 3.4.3, rollErr): the trunk's roll about the lane, off the style's (0 prone,
# 180 supine), turns the waist's rotation target by -roll_gain * roll error.
roll_gain: 1.0
# Steering (yawErr): the heading error toward the target bends the waist sideways by
# yaw_gain * yaw error; both offsets are capped at max_offset_deg.
yaw_gain: 1.0
max_offset_deg: 30

# Samples per second written to the Trajectory.
record_hz: 50
