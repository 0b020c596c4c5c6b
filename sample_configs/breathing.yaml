# Breathing patterns (thesis 3.5, Table 4.1). A pattern spans strokes_per_pattern stroke cycles
# and holds inhales_per_pattern breaths, evenly spaced. Offsets are in key-pose states (a
# 6-pose cycle has 6 states) from the start of each breath's slot: the swimmer starts to
# inhale (lungs empty) at inhale_offset_states and has full lungs at exhale_offset_states, then
# exhales until the next breath. Swimmers inhale during the arm recovery (thesis Fig. 3.7): the
# offsets below put the inhale in the recovery states of the 6-pose styles (states 4-5).
# `off` (no breathing: the torso keeps its inhaled density) needs no entry.
patterns:
  butterfly_every_stroke:
    description: "butterfly, a breath every stroke (Table 4.1: 1 inhale per 1 stroke)"
    inhales_per_pattern: 1
    strokes_per_pattern: 1
    inhale_offset_states: 4
    exhale_offset_states: 5
  butterfly_every_2nd:
    description: "butterfly, every second stroke (1 per 2)"
    inhales_per_pattern: 1
    strokes_per_pattern: 2
    inhale_offset_states: 4
    exhale_offset_states: 5
  butterfly_every_3rd:
    description: "butterfly, every third stroke (1 per 3)"
    inhales_per_pattern: 1
    strokes_per_pattern: 3
    inhale_offset_states: 4
    exhale_offset_states: 5
  crawl_every_2nd:
    description: "front crawl, every second arm stroke, one side (1 per 1 cycle)"
    inhales_per_pattern: 1
    strokes_per_pattern: 1
    inhale_offset_states: 4
    exhale_offset_states: 5
  crawl_every_4th:
    description: "front crawl, every fourth arm stroke (1 per 2 cycles)"
    inhales_per_pattern: 1
    strokes_per_pattern: 2
    inhale_offset_states: 4
    exhale_offset_states: 5
  crawl_bilateral:
    description: "front crawl, every third arm stroke, alternating sides (2 per 3 cycles)"
    inhales_per_pattern: 2
    strokes_per_pattern: 3
    inhale_offset_states: 4
    exhale_offset_states: 5
  backstroke_every_2nd:
    description: "backstroke, every second arm stroke (1 per 1 cycle)"
    inhales_per_pattern: 1
    strokes_per_pattern: 1
    inhale_offset_states: 4
    exhale_offset_states: 5
  backstroke_every_3rd:
    description: "backstroke, every third arm stroke (1 per 2 cycles)"
    inhales_per_pattern: 1
    strokes_per_pattern: 2
    inhale_offset_states: 4
    exhale_offset_states: 5
  breaststroke_every_stroke:
    description: "breaststroke, a breath every stroke (head up at the end of the insweep)"
    inhales_per_pattern: 1
    strokes_per_pattern: 1
    inhale_offset_states: 2
    exhale_offset_states: 3
