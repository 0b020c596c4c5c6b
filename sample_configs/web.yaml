# strokelab serve: the coach's web app (app/web/config.py). Command-line flags override these.

# Largest upload (video, model, calibration) in MB; a bigger body is answered 413 before it is
# stored (checked against Content-Length, and counted while it streams in).
max_upload_mb: 1024
# Uploaded videos are removed this many days after their report was made (coaches film minors);
# the report, its figures and the rendered reference stay. 0 keeps videos until deleted.
retention_days: 30
# Analysis worker processes; 0: one per core.
workers: 0
# How often (s) a job's progress is written to the database and pushed to the pages.
progress_interval_s: 0.5

live:
  # The live stream's image size (px, even numbers: the sample cameras are scaled to it) and
  # frame rate; the swimmer is simulated at real time at most.
  size: [960, 540]
  fps: 24
  jpeg_quality: 80
  # A live swim ends by itself after this many simulated seconds.
  max_seconds: 300
  # Live simulations at once (each is one process with its own renderer).
  max_running: 2

calibration:
  # Calibrating in the app (a board video for the intrinsics, then landmarks clicked on a frame
  # of the footage for the pose): the largest RMS reprojection errors (px) accepted. A board
  # calibration over max_board_rms_px fails (film the board again, sharp and filling more of the
  # image); a pose over max_pose_rms_px is refused (check the landmarks clicked).
  max_board_rms_px: 1.0
  max_pose_rms_px: 4.0
  # Frames of a board video looked at for the board before its calibration is queued: none
  # with the board is answered 422 at once.
  precheck_frames: 12
