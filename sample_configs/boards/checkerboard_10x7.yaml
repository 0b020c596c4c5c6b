# A printed checkerboard: 10 x 7 squares of 30 mm (9 x 6 inner corners). Print it flat, on stiff
# board, at 100 % scale, and measure a square: square_size_m sets the scale of the board's
# poses (the intrinsics themselves do not depend on it).
type: checkerboard
columns: 10            # squares across (inner corners: columns - 1)
rows: 7                # squares down (inner corners: rows - 1); one odd, one even: no 180 deg ambiguity
square_size_m: 0.030

# How views are picked and rejected.
calibration:
  candidate_frames: 150   # frames examined, spread evenly over a video (or a folder's images)
  max_views: 30           # of those with the board, this many are kept, as varied as possible
  min_views: 6            # fewer views with the board than this: an error
  min_corners: 6          # ChArUco only: a view needs this many corners (a checkerboard needs all)
  reject_factor: 3.0      # drop views whose RMS error exceeds 3 x the median ...
  reject_floor_px: 0.5    # ... and 0.5 px, then calibrate again
  coverage_warning: 0.5   # warn when the corners cover less of the image than this
