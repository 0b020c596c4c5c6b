# Coloured markers at the 18 skeleton keypoints (strokelab render --markers), and the marker
# pose model that finds them (strokelab model marker-pose). One file for both: the renderer
# draws these colours, the model looks for them.
#
# A marker is a sphere of radius_m around its keypoint, drawn unlit (its colour whatever the
# light). Keypoints sit inside the body (joint centres), so each sphere is moved pull_m toward
# the camera along the keypoint's own ray: its projected centre stays exactly the keypoint's
# pixel, and it shows unless another body part lies more than pull_m in front of the keypoint,
# which is also the truth file's visibility test. Hues 20 degrees apart at full saturation,
# keypoints that are neighbours on the body given hues far apart.
# radius_m 0.05 (was 0.035): at 640x360 through the deck camera (7 m) a 3.5 cm marker was ~2 px across
# after the model's resize, and the resize blended it into its palette neighbours' colours.
radius_m: 0.05
pull_m: 0.15
colors_rgb:
  head: [255, 0, 0]
  neck: [0, 255, 255]
  l_shoulder: [170, 255, 0]
  r_shoulder: [85, 0, 255]
  l_elbow: [255, 170, 0]
  r_elbow: [0, 85, 255]
  l_wrist: [0, 255, 0]
  r_wrist: [255, 0, 255]
  l_hand: [255, 85, 0]
  r_hand: [0, 170, 255]
  l_hip: [85, 255, 0]
  r_hip: [170, 0, 255]
  l_knee: [255, 255, 0]
  r_knee: [0, 0, 255]
  l_ankle: [0, 255, 85]
  r_ankle: [255, 0, 170]
  l_toe: [0, 255, 170]
  r_toe: [255, 0, 85]
