# How strokelab fits a camera's pose in the pool to landmarks (`strokelab calibrate pool`,
# vision.calibration.pool). The pool's geometry is in sample_configs/pools/; how views of a
# board are picked for the intrinsics is in each board file's `calibration:` section.
pool:
  # solvePnPRansac, then Levenberg-Marquardt on the landmarks RANSAC kept: a landmark whose
  # reprojection is off by more than ransac_threshold_px is left out (a mis-clicked or
  # mis-named point) and reported.
  ransac_threshold_px: 8.0
  ransac_iterations: 1000
  ransac_confidence: 0.999
  warn_rms_px: 3.0          # warn when the fit's RMS error over the kept landmarks exceeds this
  # A pose that fits fewer than this share of the given landmarks is an error, not a result:
  # when many disagree (pixels swapped between landmarks, a landmarks file for another camera),
  # the few that agree can fit a wrong pose exactly (a pool repeats itself every lane and every
  # 15 m), so naming the disagreeing ones is the only honest answer. Default 0.6.
  min_inlier_share: 0.6
  # The kept landmarks must spread off a line, in the pool and in the image: the spread across
  # their best-fitting line must be at least this share of the spread along it (RMS distances),
  # else the camera could turn about the line. Default 0.05.
  min_line_spread: 0.05
