# The strokelab skeleton itself (sample_configs/skeleton.yaml), 18 keypoints in its own order:
# models that emit the skeleton directly, such as the marker pose model
# (strokelab model marker-pose). Each name maps to itself.
# Only a model card's `layout: skeleton18` picks it, never an 18-keypoint output alone: other
# 18-point models (OpenPose's COCO-18, with a neck) order their points differently.
name: skeleton18
keypoints: [head, neck, l_shoulder, r_shoulder, l_elbow, r_elbow, l_wrist, r_wrist, l_hand, r_hand,
            l_hip, r_hip, l_knee, r_knee, l_ankle, r_ankle, l_toe, r_toe]
auxiliary: 0
by_count: false
skeleton:
  head: head
  neck: neck
  l_shoulder: l_shoulder
  r_shoulder: r_shoulder
  l_elbow: l_elbow
  r_elbow: r_elbow
  l_wrist: l_wrist
  r_wrist: r_wrist
  l_hand: l_hand
  r_hand: r_hand
  l_hip: l_hip
  r_hip: r_hip
  l_knee: l_knee
  r_knee: r_knee
  l_ankle: l_ankle
  r_ankle: r_ankle
  l_toe: l_toe
  r_toe: r_toe
