# The skeleton vocabulary (DESIGN.md): one set of names for MJCF sites, pose-model layouts and
# reports, in this order.
keypoints: [head, neck, l_shoulder, r_shoulder, l_elbow, r_elbow, l_wrist, r_wrist, l_hand, r_hand,
            l_hip, r_hip, l_knee, r_knee, l_ankle, r_ankle, l_toe, r_toe]
