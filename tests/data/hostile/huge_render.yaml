fidpose_scene: 1
name: hostile
camera:
  resolution: [8192, 8192]
  fx: 900
  supersample: 8
targets:
  - name: plate
    kind: markers
    list:
      - {id: 7, dictionary: DICT_6X6_250, side_m: 0.1, t_m: [0, 0, 0]}
    trajectory: {kind: static, pose: {t_m: [0, 0, 0.9], rpy_deg: [180, 0, 0]}, frames: 1}
