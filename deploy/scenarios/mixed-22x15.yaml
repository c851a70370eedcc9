# Mixed starts: the paper's arena and obstacles, each team in two start regions that
# interleave with the other's (red in the south-west and the north centre, blue in the
# north-east and the south centre), each region with its own initial heading; a team's k-th
# vehicle starts in region k mod 2. Point-symmetric (x -> 22 - x, y -> 15 - y, headings
# turned half a turn). A held-out arena: never trained or tuned on (docs/training.md,
# "Generalisation").
name: mixed-22x15
arena: {width_m: 22, height_m: 15}
obstacles:
  - {x_min_m: 9.5, y_min_m: 6.0, x_max_m: 12.5, y_max_m: 9.0}    # centre block
  - {x_min_m: 7.0, y_min_m: 2.5, x_max_m: 8.0, y_max_m: 5.0}
  - {x_min_m: 14.0, y_min_m: 10.0, x_max_m: 15.0, y_max_m: 12.5}
  - polygon: [[6.5, 10.5], [8.5, 11.0], [7.5, 12.5]]
  - polygon: [[15.5, 4.5], [13.5, 4.0], [14.5, 2.5]]
teams:
  red:
    count: 3
    start:
      - {x_min_m: 1.0, y_min_m: 1.0, x_max_m: 5.0, y_max_m: 6.0, heading_deg: 0}       # facing east
      - {x_min_m: 9.0, y_min_m: 11.0, x_max_m: 13.0, y_max_m: 14.0, heading_deg: -90}  # facing south
  blue:
    count: 3
    start:
      - {x_min_m: 17.0, y_min_m: 9.0, x_max_m: 21.0, y_max_m: 14.0, heading_deg: 180}
      - {x_min_m: 9.0, y_min_m: 1.0, x_max_m: 13.0, y_max_m: 4.0, heading_deg: 90}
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
