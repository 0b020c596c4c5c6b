# How `strokelab track` turns per-frame pose detections into one swimmer's 2D track
# (vision/tracking.py). Pixel-free: sizes are fractions of the swimmer's box diagonal.

# Keypoints scored below this are treated as not seen (a gap to fill), 0..1.
min_keypoint_score: 0.3
# People scored below this are ignored, 0..1.
min_person_score: 0.2

selection:
  # Followed from frame to frame: the person whose keypoints lie nearest the swimmer's last
  # ones, if nearer than this many box diagonals per frame since the swimmer was last seen.
  # At the start, and after the swimmer was lost for longer than gaps.max_frames, the most
  # confident person is taken (the largest box among equals).
  max_jump: 0.5
  # The crop box handed to top-down models: the last frame's keypoint extent grown by this
  # fraction of its width and height on each side.
  box_padding: 0.25

gaps:
  # Runs of up to this many missing frames of a keypoint are interpolated; longer ones stay
  # missing (NaN, score 0).
  max_frames: 10
  # linear or cubic (a cubic spline through all of the keypoint's samples).
  interpolation: linear

swaps:
  # A left/right pair is swapped when swapping its labels brings the two points nearer to
  # their previous positions by more than this fraction of the box diagonal.
  margin: 0.05

smoothing:
  # butterworth: zero-lag (forward-backward) low-pass, vision/smoothing.py; none: raw.
  filter: butterworth
  # 10 Hz: a front crawl's recovering hand, at 50 strokes/min, has motion up to 8-10 Hz; 6 Hz
  # (Winter's cutoff for walking) moved the simulated crawl's wrists and hands 7.1 px at the
  # 95th percentile at 640x360 through the deck camera and made its straight-arm recovery
  # look 40% straighter than it was (10 Hz: 1.9 px).
  cutoff_hz: 10.0
  order: 2
