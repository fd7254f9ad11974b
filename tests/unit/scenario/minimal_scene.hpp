// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace fidpose::test {

/// The smallest valid scene file: one static 2 x 2 board, two frames of 640 x 480. The scene tests change
/// one line of it at a time.
inline constexpr const char* kMinimalScene = R"(fidpose_scene: 1
name: minimal
camera:
  resolution: [640, 480]
  fx: 500
targets:
  - name: board
    kind: board
    grid: {rows: 2, cols: 2, side_m: 0.05}
    trajectory: {kind: static, pose: {t_m: [0, 0, 0.5], rpy_deg: [180, 0, 0]}, frames: 2}
)";

}  // namespace fidpose::test
