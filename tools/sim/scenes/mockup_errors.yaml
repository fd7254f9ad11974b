# mockup_rotation.yaml with the errors a real bench has and the pipeline is not told about: its
# calibration is off by 0.05 % in focal length and a third of a pixel in principal point, and each
# marker sits 0.2 mm / 0.03 deg (1 sigma) away from where the map says. fidpose eval then shows how far
# these push the errors beyond the uncertainty the pipeline propagates from its corners alone.
fidpose_scene: 1
name: mockup-errors
seed: 11
camera:
  resolution: [1280, 960]
  fx: 1100
  distortion: [-0.04, 0.01, 0, 0, 0]
  frame_rate_hz: 10
  exposure_s: 0.008
  motion_samples: 3
  supersample: 4
  sensor:
    black_level: 20
    white_level: 230
    blur_sigma_px: 0.7
    read_noise_dn: 1.5
    gain_e_per_dn: 6
    vignetting: {cos4: true}
  calibration_error: {fx_rel: 0.0005, fy_rel: 0.0005, cx_px: 0.3, cy_px: -0.2}
background: {kind: uniform, reflectance: 0.2}
targets:
  - name: mockup
    kind: box
    size_m: [0.40, 0.30, 0.30]
    face_reflectance: 0.55
    placement_error: {sigma_m: 0.0002, sigma_deg: 0.03}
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
