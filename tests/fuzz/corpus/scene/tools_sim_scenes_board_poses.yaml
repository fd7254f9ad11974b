# A planar 3 x 4 board held at a list of poses, each for a few frames. Rendered at supersample 1, the
# fast preview setting (1000 frames in about 25 s): its edges are not faithful enough for metrology, see
# "Faithful edges" in src/scenario/scene_format.md.
fidpose_scene: 1
name: board-poses
seed: 3
camera:
  resolution: [1280, 960]
  fx: 1000
  frame_rate_hz: 15
  sensor: {black_level: 25, white_level: 225, blur_sigma_px: 0.6, read_noise_dn: 2.0}
background: {kind: gradient, reflectance: 0.35, slope_per_px: 0.0002, angle_deg: 30}
targets:
  - name: board
    kind: board
    grid: {rows: 3, cols: 4, side_m: 0.08, gap_m: 0.016, dictionary: DICT_6X6_250, first_id: 0}
    trajectory:
      kind: poses
      frames_per_pose: 4
      poses:
        - {t_m: [0, 0, 0.8], rpy_deg: [180, 0, 0]}
        - {t_m: [0.1, -0.05, 1.0], rpy_deg: [160, 20, 10]}
        - {t_m: [-0.15, 0.1, 1.3], rpy_deg: [200, -35, -20]}
        - {t_m: [0.05, 0.05, 2.0], rpy_deg: [185, 10, 90]}
