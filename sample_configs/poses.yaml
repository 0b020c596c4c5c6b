# Named whole-body poses as joint targets in degrees, by joint name. A name without side
# (`shoulder_flexion`) sets both sides; a sided one (`l_shoulder_flexion`) overrides it.
# Joints not named are at 0 (the standing pose of swimmer.yaml). Values must lie within the
# limits of the joint set in use.

# The relaxed swimmer of `strokelab float`: the standing pose, arms at the sides, elbows and
# knees a little bent (off their limits, as in a resting body).
relaxed:
  elbow_flexion: 10
  knee_flexion: 5

# The streamlined glide (arms overhead, hands together, legs long, toes pointed): the pose in
# which passive drag is measured (Narita et al. 2017, J Biomech 54:123).
streamline:
  shoulder_flexion: 175
  shoulder_abduction: -8
  ankle_plantarflexion: 70
