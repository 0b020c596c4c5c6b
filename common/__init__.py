"""strokelab.common: what ``sim`` and ``vision`` both need and neither owns: config files with
line-accurate errors, atomic output files, the base of user-facing errors.

It imports neither ``sim`` nor ``vision`` (nor MuJoCo, nor OpenCV).
"""
