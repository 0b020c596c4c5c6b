"""strokelab's sample configs (YAML and TOML), shipped as package data and found through
:func:`common.paths.sample_configs_dir`. This file only makes the folder a package."""
