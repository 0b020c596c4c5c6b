# BlazePose-33 landmarks (MediaPipe Pose), in the model's output order, and how they map onto the
# strokelab skeleton (sample_configs/skeleton.yaml). The landmark model emits 39 points: these 33
# and 6 auxiliary ones (the region-of-interest points MediaPipe uses to track the crop), which
# are not keypoints and are dropped.
# A skeleton name maps to one landmark (direct), to a list of them (their mean; the score is
# the mean of their scores), or to null (absent).
name: blazepose33
keypoints: [nose, left_eye_inner, left_eye, left_eye_outer, right_eye_inner, right_eye,
            right_eye_outer, left_ear, right_ear, mouth_left, mouth_right, left_shoulder,
            right_shoulder, left_elbow, right_elbow, left_wrist, right_wrist, left_pinky,
            right_pinky, left_index, right_index, left_thumb, right_thumb, left_hip, right_hip,
            left_knee, right_knee, left_ankle, right_ankle, left_heel, right_heel,
            left_foot_index, right_foot_index]
auxiliary: 6
skeleton:
  head: [nose, left_eye, right_eye, left_ear, right_ear]
  neck: [left_shoulder, right_shoulder]
  l_shoulder: left_shoulder
  r_shoulder: right_shoulder
  l_elbow: left_elbow
  r_elbow: right_elbow
  l_wrist: left_wrist
  r_wrist: right_wrist
  l_hand: left_index
  r_hand: right_index
  l_hip: left_hip
  r_hip: right_hip
  l_knee: left_knee
  r_knee: right_knee
  l_ankle: left_ankle
  r_ankle: right_ankle
  l_toe: left_foot_index
  r_toe: right_foot_index
