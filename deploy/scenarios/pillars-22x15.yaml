# The paper's 22 m x 15 m arena with another obstacle layout: six pillars and two walls from
# the long sides, point-symmetric (x -> 22 - x, y -> 15 - y), the paper's start regions. A
# held-out arena: never trained or tuned on (docs/training.md, "Generalisation").
name: pillars-22x15
arena: {width_m: 22, height_m: 15}
obstacles:
  - {x_min_m: 7.0, y_min_m: 3.0, x_max_m: 8.0, y_max_m: 4.0}
  - {x_min_m: 14.0, y_min_m: 11.0, x_max_m: 15.0, y_max_m: 12.0}
  - {x_min_m: 7.0, y_min_m: 11.0, x_max_m: 8.0, y_max_m: 12.0}
  - {x_min_m: 14.0, y_min_m: 3.0, x_max_m: 15.0, y_max_m: 4.0}
  - {x_min_m: 10.5, y_min_m: 5.0, x_max_m: 11.5, y_max_m: 6.0}
  - {x_min_m: 10.5, y_min_m: 9.0, x_max_m: 11.5, y_max_m: 10.0}
  - {x_min_m: 10.75, y_min_m: 0.0, x_max_m: 11.25, y_max_m: 3.0}      # wall from the south side
  - {x_min_m: 10.75, y_min_m: 12.0, x_max_m: 11.25, y_max_m: 15.0}    # and its image from the north
teams:
  red: {count: 3, start: {x_min_m: 1.0, y_min_m: 1.0, x_max_m: 5.0, y_max_m: 14.0}}
  blue: {count: 3, start: {x_min_m: 17.0, y_min_m: 1.0, x_max_m: 21.0, y_max_m: 14.0}}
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
  max_steps: 512         # the paper's maximum episode length; then a draw
bridge:
  pose_rate_hz: 10
  detection_rate_hz: 10
  mocap_noise_m: 0
  mocap_latency_s: 0
  mocap_dropout_start_s: -1
  mocap_dropout_duration_s: 0
  command_timeout_s: 0.5
  lockstep_timeout_s: 1.0
