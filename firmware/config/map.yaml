# Example marker map for the example configs (src/map/marker_map_format.md): four DICT_6X6_250 markers of
# 50 mm at the corners of a 300 mm x 200 mm board, T at the board's centre. Replace it with your target's
# map (`fidpose map build`); a node uses it until an upload is accepted.
fidpose_map: 1
name: "example-board"
version: 1
frame: "T at the board centre; x right, y up, z out of the board"
markers:
  - {id: 0, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [-0.125, 0.075, 0], q_wxyz: [1, 0, 0, 0]}
  - {id: 1, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.125, 0.075, 0], q_wxyz: [1, 0, 0, 0]}
  - {id: 2, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.125, -0.075, 0], q_wxyz: [1, 0, 0, 0]}
  - {id: 3, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [-0.125, -0.075, 0], q_wxyz: [1, 0, 0, 0]}
