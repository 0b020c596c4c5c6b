"""strokelab.vision: cameras, calibration, rendering, pose models and 2D tracks.

Knows nothing of MuJoCo; ``vision`` and ``sim`` never import each other.
"""
