// SPDX-License-Identifier: Apache-2.0
#include "map/grid_board.hpp"

#include <cmath>
#include <cstdio>

#include "dots/dot_layout.hpp"

namespace fidpose {
namespace {

constexpr const char* kCentreFrame =
    "T at the centre of the board's marker area; x right, y up as printed, z out of the board";
constexpr const char* kBottomLeftFrame =
    "T at the outer bottom-left corner of the bottom-left marker; x right, y up as printed, z out of the "
    "board";

Status checkGrid(int rows, int cols, double side_m, double gap_m, const MarkerMap* map) {
  if (map == nullptr) return Status::failure(StatusCode::kInvalidArgument, "no map given");
  if (rows < 1 || cols < 1 || rows > 4096 || cols > 4096) {
    return Status::failure(StatusCode::kInvalidArgument, "board rows and cols must be 1..4096");
  }
  if (!std::isfinite(side_m) || side_m <= 0.0) {
    return Status::failure(StatusCode::kInvalidArgument, "marker side must be positive and finite");
  }
  if (!std::isfinite(gap_m) || gap_m < 0.0) {
    return Status::failure(StatusCode::kInvalidArgument, "marker gap must be non-negative and finite");
  }
  if (static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) > map->capacity()) {
    return Status::failure(StatusCode::kCapacityExceeded, "board has more markers than the map's capacity");
  }
  return Status::success();
}

// T_T_M of marker (r, c): axes parallel to T, centre as documented in grid_board.hpp.
Eigen::Isometry3d cellPose(int r, int c, int rows, int cols, double side_m, double gap_m,
                           BoardOrigin origin) {
  const double pitch = side_m + gap_m;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (origin == BoardOrigin::kCentre) {
    T.translation() = Eigen::Vector3d((c - 0.5 * (cols - 1)) * pitch, (0.5 * (rows - 1) - r) * pitch, 0.0);
  } else {
    T.translation() = Eigen::Vector3d(c * pitch + 0.5 * side_m, (rows - 1 - r) * pitch + 0.5 * side_m, 0.0);
  }
  return T;
}

void describe(MarkerMap* map, int rows, int cols, const char* kind, BoardOrigin origin) {
  char name[MarkerMap::kMaxNameLength + 1];
  std::snprintf(name, sizeof(name), "grid %dx%d %s", rows, cols, kind);
  (void)map->setName(name);
  (void)map->setFrame(origin == BoardOrigin::kCentre ? kCentreFrame : kBottomLeftFrame);
}

}  // namespace

Status makeGridBoard(int rows, int cols, double side_m, double gap_m, DictionaryId dictionary_id,
                     int first_id, MarkerMap* map, BoardOrigin origin) {
  if (const Status s = checkGrid(rows, cols, side_m, gap_m, map); !s.ok()) return s;
  const int k = static_cast<int>(dictionary_id);
  if (k < 0 || k >= kDictionaryCount)
    return Status::failure(StatusCode::kInvalidArgument, "unknown dictionary");
  const Dictionary& dict = dictionary(dictionary_id);
  if (first_id < 0 || first_id > dict.marker_count - rows * cols) {
    return Status::failure(StatusCode::kInvalidArgument, "board ids fall outside the dictionary");
  }
  map->clear();
  describe(map, rows, cols, dict.name, origin);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const MapMarker m = MapMarker::coded(dictionary_id, first_id + r * cols + c, side_m,
                                           cellPose(r, c, rows, cols, side_m, gap_m, origin));
      if (const Status s = map->add(m); !s.ok()) return s;  // cannot happen after the checks above
    }
  }
  return Status::success();
}

Status makeDotGridBoard(int rows, int cols, double side_m, double gap_m, int first_dots, MarkerMap* map,
                        BoardOrigin origin) {
  if (const Status s = checkGrid(rows, cols, side_m, gap_m, map); !s.ok()) return s;
  if (first_dots < 1 || first_dots + rows * cols - 1 > kMaxDots) {
    return Status::failure(StatusCode::kInvalidArgument, "board dot counts fall outside 1..9");
  }
  map->clear();
  describe(map, rows, cols, "dots", origin);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const MapMarker m = MapMarker::dotted(first_dots + r * cols + c, side_m,
                                            cellPose(r, c, rows, cols, side_m, gap_m, origin));
      if (const Status s = map->add(m); !s.ok()) return s;
    }
  }
  return Status::success();
}

}  // namespace fidpose
