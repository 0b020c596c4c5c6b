"""strokelab.sim: the physics-based reference swimmer (MuJoCo, voxel water, control).

Knows nothing of pixels; ``vision`` and ``sim`` never import each other.
"""
