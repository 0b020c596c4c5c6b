"""The comparison of an observed swimmer with the reference: joint angles (one definition for
both sides), kinematic events, cycles and phases. Pure functions on keypoint arrays; nothing
here reads video or runs a simulation."""
