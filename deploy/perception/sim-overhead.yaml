# The overhead camera of the simulated arena (paper-3v3: 22 m x 15 m). The sim bridge
# renders its frames from this file and `swarm perception` localises with it, so the two
# always agree. A real camera gets its own file: its calibration, its pose, its tags.
calibration: sim-overhead-calibration.yaml   # OpenCV format, relative to this file
camera_to_arena:
  position_m: [11.0, 7.5, 21.5]   # above the arena's centre
  rpy_deg: [180, 0, 0]            # looking straight down, the image's top towards +y
tag:
  family: tag36h11
  size_m: 0.3      # the black square's edge
  x_m: 0           # the tag's centre in the vehicle frame (x forward, y left)
  y_m: 0
  z_m: 0.25        # height of the tag's face above the floor
  yaw_deg: 0       # the tag's top edge points forward
  id_offset: 0     # vehicle id = tag id + id_offset
detector:
  decimate: 1.0
  threads: 1
  refine_edges: true
  sigma: 0.0
  sharpening: 0.5
  max_hamming: 1
  min_decision_margin: 20
  min_white_black_diff: 30   # flat tiles skipped: sensor noise costs 10x without it
pose:
  method: plane    # plane (the tag's known height) or pnp (6-DoF, then projected)
  min_quality: 0.05
