# The onboard camera of a simulated vehicle: it looks forward and sees the tags on the arena's
# walls and obstacles (the scenario's `wall_tags`); `swarm perception --vehicle N` localises
# vehicle N from them with the pnp method. The sim bridge renders each carrying vehicle's
# frames from this file (the scenario's `onboard_camera`), so the two always agree.
calibration: sim-onboard-calibration.yaml   # OpenCV format, relative to this file
camera_to_vehicle:
  position_m: [0.15, 0.0, 0.3]    # at the front, 0.3 m above the floor
  rpy_deg: [-90, 0, -90]          # looking forward (the vehicle's x), the image's top up
detector:
  decimate: 1.0
  threads: 1
  refine_edges: true
  sigma: 0.0
  sharpening: 0.5
  max_hamming: 1
  min_decision_margin: 20
  min_white_black_diff: 30
pose:
  method: pnp      # an onboard camera localises its vehicle from the wall tags: pnp only
  min_quality: 0.05
