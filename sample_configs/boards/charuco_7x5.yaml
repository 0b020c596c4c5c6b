# A ChArUco board: 7 x 5 squares of 40 mm with 30 mm ArUco markers from DICT_5X5_100 in the
# white squares (OpenCV's CharucoBoard layout; partial views are fine). Print at 100 % scale.
type: charuco
columns: 7             # squares across
rows: 5                # squares down
square_size_m: 0.040
marker_size_m: 0.030
dictionary: DICT_5X5_100   # any cv2.aruco DICT_* name
legacy_pattern: false  # true for boards made with OpenCV < 4.6 or calib.io with an even row count

# How views are picked and rejected.
calibration:
  candidate_frames: 150   # frames examined, spread evenly over a video (or a folder's images)
  max_views: 30           # of those with the board, this many are kept, as varied as possible
  min_views: 6            # fewer views with the board than this: an error
  min_corners: 8          # a view needs at least this many ChArUco corners
  reject_factor: 3.0      # drop views whose RMS error exceeds 3 x the median ...
  reject_floor_px: 0.5    # ... and 0.5 px, then calibrate again
  coverage_warning: 0.5   # warn when the corners cover less of the image than this
