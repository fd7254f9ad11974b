fidpose_scene: 1
name: hostile
camera:
  resolution: [64, 64]
  fx: 900
  supersample: 1
targets:
  - name: "../../../x"
    kind: markers
    list:
      - {id: 7, dictionary: DICT_6X6_250, side_m: 0.1, t_m: [0, 0, 0]}
    trajectory: {kind: static, pose: {t_m: [0, 0, 0.9], rpy_deg: [180, 0, 0]}, frames: 1}
