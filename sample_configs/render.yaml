# How strokelab renders a simulated swim (strokelab render, vision.render): the pool, where the
# swimmer is in it, colours (RGB 0-255) and the water's look. Markers: markers.yaml.
#
# The pool comes from sample_configs/pools/ (FINA geometry: lane lines on the bottom, T ends,
# end-wall targets). The trajectory's own frame has y = 0 on its start line; it is placed on
# the centre line of `lane` (0-based from the right facing the turn wall, as the pool files
# count), which the sample cameras film.
pool: long_course_50m
lane: 1

colors:
  floor: [205, 222, 226]       # pale tiles
  lane_line: [25, 30, 45]      # the dark bottom lines and T's (FINA: 0.2-0.3 m wide)
  wall: [215, 228, 232]
  deck: [190, 185, 175]
  skin: [222, 180, 150]
  suit: [30, 32, 40]           # the pelvis
  cap: [240, 240, 245]         # the head
  water: [40, 120, 160]        # what distance fades everything under water to
  sky: [200, 215, 230]         # above water, where nothing is hit
  surface_below: [215, 235, 240]  # the surface seen from under water

lane_line_width_m: 0.25
lane_t_length_m: 1.0

water:
  # Light fades under water as exp(-path / attenuation_m) toward colors.water (clear pool water:
  # visibility of tens of metres; 12 m keeps a swimmer 4 m away at 72% of its colour).
  attenuation_m: 12.0
  # From under water the surface is mostly a bright mirror (total internal reflection beyond
  # 48.6 degrees): what lies above it is seen at this much opacity of colors.surface_below.
  surface_below_opacity: 0.85
  # From above, the surface reflects this share of colors.sky over what lies beneath.
  surface_reflectance: 0.08

light:
  # Surfaces are lit by one distant light from above (the hall's lamps), this many degrees
  # above the horizon, coming from the -y side, plus ambient light: a surface's colour times
  # ambient + (1 - ambient) |cos(angle to the light)|, both sides of a surface lit alike (pool
  # planes are seen from inside). Markers are unlit.
  elevation_deg: 70.0
  ambient: 0.45

# Anti-aliasing: samples per pixel (0 = none, or 2, 4, 8). 4 smooths edges at 2.3x the cost
# of rendering on llvmpipe (CPU OpenGL); without, a 1280x720 frame renders at over 20 fps.
multisample: 0

# The swimmer's box faces are cut into cells this big (pool planes into 0.5 m cells), so that an
# air camera's refraction, applied to vertices, bends them smoothly; triangles that cross the
# surface are also cut along it, so each side bends on its own.
refraction_cell_m: 0.08

# The most memory one render may take, MB (1 MB = 2^20 bytes). A frame costs about 90 bytes per
# pixel of its canvas (the image, or for a distorting lens its larger ideal image), plus 8 per
# multisample: 1280x720 ~ 80 MB, 3840x2160 ~ 700 MB. A size beyond it is refused before anything
# is allocated (10000x10000 would take 8.4 GB and swap the machine to a halt).
memory_budget_mb: 4096
