# paper-3v3 with tags on the walls and the obstacles' faces, an onboard camera on every
# vehicle and motion capture out from 5 s to 15 s of sim time: the agents go on with the
# poses `swarm perception --vehicle N` finds from what their own camera sees of the tags
# (deploy/manifests/3v3-onboard.yaml runs it). No overhead camera.
name: onboard-3v3
arena: {width_m: 22, height_m: 15}
obstacles:
  - {x_min_m: 9.5, y_min_m: 6.0, x_max_m: 12.5, y_max_m: 9.0}    # centre block
  - {x_min_m: 7.0, y_min_m: 2.5, x_max_m: 8.0, y_max_m: 5.0}
  - {x_min_m: 14.0, y_min_m: 10.0, x_max_m: 15.0, y_max_m: 12.5}
  - polygon: [[6.5, 10.5], [8.5, 11.0], [7.5, 12.5]]
  - polygon: [[15.5, 4.5], [13.5, 4.0], [14.5, 2.5]]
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
  mocap_dropout_start_s: 5
  mocap_dropout_duration_s: 10
  command_timeout_s: 0.5
  lockstep_timeout_s: 1.0
wall_tags:                 # tag36h11, upright, facing into the arena (ids clear of the vehicles' 1-6)
  size_m: 0.3
  z_m: 0.3                 # the centres, at the onboard camera's height
  tags:
    - {id: 100, x_m: 1.5, y_m: 0.0, facing_deg: 90}    # south wall
    - {id: 101, x_m: 4.0, y_m: 0.0, facing_deg: 90}
    - {id: 102, x_m: 6.5, y_m: 0.0, facing_deg: 90}
    - {id: 103, x_m: 9.0, y_m: 0.0, facing_deg: 90}
    - {id: 104, x_m: 11.0, y_m: 0.0, facing_deg: 90}
    - {id: 105, x_m: 13.0, y_m: 0.0, facing_deg: 90}
    - {id: 106, x_m: 15.5, y_m: 0.0, facing_deg: 90}
    - {id: 107, x_m: 18.0, y_m: 0.0, facing_deg: 90}
    - {id: 108, x_m: 20.5, y_m: 0.0, facing_deg: 90}
    - {id: 109, x_m: 1.5, y_m: 15.0, facing_deg: -90}    # north wall
    - {id: 110, x_m: 4.0, y_m: 15.0, facing_deg: -90}
    - {id: 111, x_m: 6.5, y_m: 15.0, facing_deg: -90}
    - {id: 112, x_m: 9.0, y_m: 15.0, facing_deg: -90}
    - {id: 113, x_m: 11.0, y_m: 15.0, facing_deg: -90}
    - {id: 114, x_m: 13.0, y_m: 15.0, facing_deg: -90}
    - {id: 115, x_m: 15.5, y_m: 15.0, facing_deg: -90}
    - {id: 116, x_m: 18.0, y_m: 15.0, facing_deg: -90}
    - {id: 117, x_m: 20.5, y_m: 15.0, facing_deg: -90}
    - {id: 118, x_m: 0.0, y_m: 1.5, facing_deg: 0}    # west wall
    - {id: 119, x_m: 0.0, y_m: 4.0, facing_deg: 0}
    - {id: 120, x_m: 0.0, y_m: 6.5, facing_deg: 0}
    - {id: 121, x_m: 0.0, y_m: 9.0, facing_deg: 0}
    - {id: 122, x_m: 0.0, y_m: 11.5, facing_deg: 0}
    - {id: 123, x_m: 0.0, y_m: 13.5, facing_deg: 0}
    - {id: 124, x_m: 22.0, y_m: 1.5, facing_deg: 180}    # east wall
    - {id: 125, x_m: 22.0, y_m: 4.0, facing_deg: 180}
    - {id: 126, x_m: 22.0, y_m: 6.5, facing_deg: 180}
    - {id: 127, x_m: 22.0, y_m: 9.0, facing_deg: 180}
    - {id: 128, x_m: 22.0, y_m: 11.5, facing_deg: 180}
    - {id: 129, x_m: 22.0, y_m: 13.5, facing_deg: 180}
    - {id: 130, x_m: 9.5, y_m: 7.5, facing_deg: 180}
    - {id: 131, x_m: 12.5, y_m: 7.5, facing_deg: 0}
    - {id: 132, x_m: 11.0, y_m: 6.0, facing_deg: -90}
    - {id: 133, x_m: 11.0, y_m: 9.0, facing_deg: 90}
    - {id: 134, x_m: 7.0, y_m: 3.75, facing_deg: 180}    # the small boxes
    - {id: 135, x_m: 8.0, y_m: 3.75, facing_deg: 0}
    - {id: 136, x_m: 14.0, y_m: 11.25, facing_deg: 180}
    - {id: 137, x_m: 15.0, y_m: 11.25, facing_deg: 0}
onboard_camera:            # the bridge renders what each listed vehicle's camera sees
  config: ../perception/sim-onboard.yaml   # geometry: the file swarm perception reads
  vehicles: [1, 2, 3, 4, 5, 6]   # every vehicle
  rate_hz: 10
  camera_id: 100           # vehicle v's frames: camera 100 + v
  exposure: 1.0
  blur_sigma_px: 0
  noise_sigma: 2           # grey levels
