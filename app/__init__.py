"""strokelab.app: the teaching tool (analysis, reports, CLI, web); the only package using both
``sim`` and ``vision``."""
