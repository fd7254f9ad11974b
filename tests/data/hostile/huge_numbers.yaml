fidpose_map: 1
name: big
version: 1
markers:
  - {id: 7, dictionary: DICT_6X6_250, side_m: 1e300, t_m: [1e308, 0, 0], q_wxyz: [1, 0, 0, 0]}
