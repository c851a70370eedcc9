# A larger arena with its own obstacle layout: 30 m x 20 m, point-symmetric (x -> 30 - x,
# y -> 20 - y maps it onto itself), start regions along the short walls. A held-out arena:
# never trained or tuned on (docs/training.md, "Generalisation"). The time limit grows with
# the arena (700 steps instead of 512); everything else is paper-3v3.yaml's.
name: arena-30x20
arena: {width_m: 30, height_m: 20}
obstacles:
  - {x_min_m: 13.5, y_min_m: 8.5, x_max_m: 16.5, y_max_m: 11.5}    # centre block
  - {x_min_m: 8.0, y_min_m: 3.0, x_max_m: 9.5, y_max_m: 7.0}
  - {x_min_m: 20.5, y_min_m: 13.0, x_max_m: 22.0, y_max_m: 17.0}
  - {x_min_m: 19.0, y_min_m: 4.0, x_max_m: 21.0, y_max_m: 5.5}
  - {x_min_m: 9.0, y_min_m: 14.5, x_max_m: 11.0, y_max_m: 16.0}
  - polygon: [[6.0, 14.0], [8.0, 15.0], [7.0, 17.0]]
  - polygon: [[24.0, 6.0], [22.0, 5.0], [23.0, 3.0]]    # the first triangle turned half a turn
teams:
  red: {count: 3, start: {x_min_m: 1.0, y_min_m: 1.0, x_max_m: 5.0, y_max_m: 19.0}}
  blue: {count: 3, start: {x_min_m: 25.0, y_min_m: 1.0, x_max_m: 29.0, y_max_m: 19.0}}
vehicle:
  radius_m: 0.2          # chosen
  max_speed_mps: 1.5
  max_accel_mps2: 1.5    # chosen
sensor:
  detection_radius_m: 2.0
weapon:
  attack_radius_m: 1.5
  attack_sector_deg: 80
  missiles: 2
  hit_probability: 1.0   # chosen
  missile_speed_mps: 0   # chosen: 0 = instant hit
  missile_max_flight_s: 3
time:
  dt_s: 0.1              # chosen
  max_steps: 700         # the paper's 512 grown with the arena; then a draw
bridge:
  pose_rate_hz: 10
  detection_rate_hz: 10
  mocap_noise_m: 0
  mocap_latency_s: 0
  mocap_dropout_start_s: -1
  mocap_dropout_duration_s: 0
  command_timeout_s: 0.5
  lockstep_timeout_s: 1.0
