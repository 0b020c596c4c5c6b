# The pool and the water model (thesis 3.3; DESIGN.md "Water" and "Drag").
# The pool frame: x along the lane (swimming direction), y across, z up, water surface at z = 0.

# FINA competition water is 25-28 C: 997.05-996.24 kg/m^3 (thesis 3.3.3).
water_density_kg_m3: 996.6
gravity_m_s2: 9.81

# A long-course pool; the thesis' 100 m experiments use a longer pool, not turns.
pool:
  length_m: 50.0
  width_m: 25.0
  depth_m: 2.0

# Each segment is cut into voxels_per_axis^3 voxels for buoyancy (and for the `thesis` drag), and
# each face into voxels_per_axis^2 patches for the `surface` drag. The thesis found speeds settle
# from 8 on (its Fig. 5.1) and real time up to 10 (Fig. 5.2). Allowed: 1-32.
voxels_per_axis: 8

# Which drag law: `surface` (default) or `thesis`.
fluid_model: surface

# `thesis`: per voxel F = -1/2 rho C_d A_p |u| u, A_p the product of the voxel's two largest edges,
# C_d of an angled cube (thesis 3.3.3). Its total area grows with voxels_per_axis (v^3 voxels of
# area ~1/v^2), so its drag grows about linearly with v: kept to reproduce the thesis.
thesis_drag:
  drag_coefficient: 0.8

# `surface`: per face patch, pressure 1/2 rho C_d dA (n.u)^2 along -n on leading patches (C_d per
# segment, swimmer.yaml) and skin friction 1/2 rho C_f dA |u_t| u_t along the face. Patches of a
# segment that lie inside (or within cover_tolerance_m of) the parent or child segment it is
# jointed to, near that joint, in the standing pose, are covered and feel nothing.
surface_drag:
  skin_friction_coefficient: 0.007
  cover_tolerance_m: 0.005

# MuJoCo time step. The prototype found the same crawl speed at 0.01 s as at 0.0025 s.
timestep_s: 0.01
