# A water body long enough for the thesis' experiments (chapter 5: swims of 25, 50 and 100 m
# from the start; its "swimming pool" was a box of its own size): the pool of water.yaml made
# 110 m long, so that a 100 m swim from the start (x = 2 m) ends 8 m before the far wall.
# `strokelab sweep ... --water sample_configs/water_long.yaml --distance 100`. Everything else
# is water.yaml's (tests/app/test_sweep.py holds them equal but for the length).
water_density_kg_m3: 996.6
gravity_m_s2: 9.81

pool:
  length_m: 110.0
  width_m: 25.0
  depth_m: 2.0

voxels_per_axis: 8

fluid_model: surface

thesis_drag:
  drag_coefficient: 0.8

surface_drag:
  skin_friction_coefficient: 0.007
  cover_tolerance_m: 0.005

timestep_s: 0.01
