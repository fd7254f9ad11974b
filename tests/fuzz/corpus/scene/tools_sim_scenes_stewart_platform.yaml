# The Stewart-platform paper's bench: its 13 poses of the platform top (three 100 mm ArUco markers) seen
# from above by one camera of 2208 x 1242 pixels at 15 fps, each pose held for 5 frames, 3 runs.
fidpose_scene: 1
name: stewart-platform
seed: 5
camera:
  resolution: [2208, 1242]
  fx: 1060
  frame_rate_hz: 15
  supersample: 4
  # Above the base looking down: C's z along -z of the base, 2 m up.
  pose: {t_m: [0, 0, 2.0], rpy_deg: [180, 0, 0]}
  sensor: {black_level: 15, white_level: 235, blur_sigma_px: 0.8, read_noise_dn: 1.0, gain_e_per_dn: 4}
background: {kind: uniform, reflectance: 0.3}
targets:
  - name: platform
    kind: stewart_top
    plate_radius_m: 0.32
    marker_radius_m: 0.17
    side_m: 0.1
    dictionary: DICT_ARUCO_ORIGINAL
    ids: [11, 22, 33]
    trajectory:
      kind: stewart_table
      frames_per_pose: 5
      runs: 3
      run_gap_s: 2
