# A dot-marker board visiting the five ISO 9283 poses of a 300 mm test cube, three runs: pose accuracy
# (AP) and repeatability (RP) of the measuring chain.
fidpose_scene: 1
name: iso9283-dots
seed: 9
camera:
  resolution: [1280, 960]
  fx: 1200
  frame_rate_hz: 20
  supersample: 4
  sensor: {black_level: 20, white_level: 230, blur_sigma_px: 0.7, read_noise_dn: 1.5, gain_e_per_dn: 8}
background: {kind: uniform, reflectance: 0.4}
targets:
  - name: dots
    kind: board
    grid: {rows: 3, cols: 3, side_m: 0.07, gap_m: 0.02, dots: true}
    trajectory:
      kind: iso9283
      centre_m: [0, 0, 1.2]
      size_m: [0.3, 0.3, 0.3]
      orientation_rpy_deg: [180, 10, 0]
      frames_per_pose: 6
      runs: 3
