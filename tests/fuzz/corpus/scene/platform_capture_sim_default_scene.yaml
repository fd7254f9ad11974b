# The sim capture's built-in scene, a copy of tools/sim/scenes/mockup_rotation.yaml rendered at
# supersample 1 (not 4) so that a 1280 x 960 frame renders within the 10 Hz frame period on the node and the
# renderer needs tens of megabytes rather than ~0.4 GB; edges are then area-sampled and blurred per pixel.
#
# A satellite mock-up on the spacecraft paper's bench: a box with marker grids on three faces, turning
# on a rotation stage carried toward the camera by a linear slide; motion blur from an 8 ms exposure,
# photon and read noise, vignetting, lens distortion, edges area-sampled.
# The pipeline is given the true calibration and map: its errors are its own (mockup_errors.yaml adds
# a calibration error and marker placement errors).
fidpose_scene: 1
name: mockup-rotation
seed: 11
camera:
  resolution: [1280, 960]
  fx: 1100
  distortion: [-0.04, 0.01, 0, 0, 0]
  frame_rate_hz: 10
  exposure_s: 0.008
  motion_samples: 3
  supersample: 1
  sensor:
    black_level: 20
    white_level: 230
    blur_sigma_px: 0.7
    read_noise_dn: 1.5
    gain_e_per_dn: 6
    vignetting: {cos4: true}
background: {kind: uniform, reflectance: 0.2}
targets:
  - name: mockup
    kind: box
    size_m: [0.40, 0.30, 0.30]
    face_reflectance: 0.55
    faces:
      - {face: +z, grid: {rows: 2, cols: 3, side_m: 0.08, gap_m: 0.035, dictionary: DICT_6X6_250, first_id: 0}}
      - {face: +x, grid: {rows: 2, cols: 2, side_m: 0.08, gap_m: 0.035, dictionary: DICT_6X6_250, first_id: 10}}
      - {face: -x, grid: {rows: 2, cols: 2, side_m: 0.08, gap_m: 0.035, dictionary: DICT_6X6_250, first_id: 20}}
    trajectory:
      kind: rotation_slide
      # T's y up and z toward the camera (C has y down, z forward): rpy (180, 0, 0), 1.6 m away.
      start: {t_m: [0, 0, 1.6], rpy_deg: [180, -30, 0]}
      axis: [0, 1, 0]
      pivot_m: [0, 0, 1.6]
      rate_deg_s: 10
      slide: [0, 0, -1]
      speed_m_s: 0.03
      frames: 60
