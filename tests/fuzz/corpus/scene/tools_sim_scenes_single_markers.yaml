# Markers placed one by one (two dictionaries) on a plate, static, for a quick look.
fidpose_scene: 1
name: single-markers
camera:
  resolution: [1024, 768]
  fx: 900
  supersample: 4
  sensor: {blur_sigma_px: 0.6, read_noise_dn: 2}
targets:
  - name: plate
    kind: markers
    list:
      - {id: 7, dictionary: DICT_6X6_250, side_m: 0.1, t_m: [-0.1, 0, 0]}
      - {id: 3, dictionary: DICT_APRILTAG_36h11, side_m: 0.1, t_m: [0.1, 0, 0], rpy_deg: [0, 0, 15]}
    plates:
      - {size_m: [0.4, 0.2], reflectance: 0.85}
    trajectory: {kind: static, pose: {t_m: [0, 0, 0.9], rpy_deg: [180, 15, 0]}, frames: 3}
