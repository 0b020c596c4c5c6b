# COCO-17 keypoints (HRNet, ViTPose, RTMPose, YOLO-pose, MoveNet), in the models' output order,
# and how they map onto the strokelab skeleton (sample_configs/skeleton.yaml).
# A skeleton name maps to one model keypoint (direct), to a list of them (their mean; the score
# is the mean of their scores), or to null (the layout has no such point: its
# position is NaN and its score 0).
name: coco17
keypoints: [nose, left_eye, right_eye, left_ear, right_ear, left_shoulder, right_shoulder,
            left_elbow, right_elbow, left_wrist, right_wrist, left_hip, right_hip, left_knee,
            right_knee, left_ankle, right_ankle]
auxiliary: 0
skeleton:
  head: [nose, left_eye, right_eye, left_ear, right_ear]
  neck: [left_shoulder, right_shoulder]
  l_shoulder: left_shoulder
  r_shoulder: right_shoulder
  l_elbow: left_elbow
  r_elbow: right_elbow
  l_wrist: left_wrist
  r_wrist: right_wrist
  l_hand: null
  r_hand: null
  l_hip: left_hip
  r_hip: right_hip
  l_knee: left_knee
  r_knee: right_knee
  l_ankle: left_ankle
  r_ankle: right_ankle
  l_toe: null
  r_toe: null
