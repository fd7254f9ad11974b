// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>

#include "fidpose/map_upload_t.hpp"
#include "map/marker_map.hpp"

namespace fidpose::node {

/// Why an upload was refused: a map_ack_t REASON_* value and a NUL-terminated ASCII detail that fits
/// map_ack_t.reason_text. Fixed size; filled without allocating.
struct UploadVerdict {
  std::int8_t reason = 0;  ///< map_ack_t::REASON_ACCEPTED when nothing is wrong
  char text[64] = {};      ///< e.g. "marker 3 (id 12): side_m: must be a positive finite number"

  [[nodiscard]] bool accepted() const { return reason == 0; }
  /// A verdict with `reason` and a printf-formatted detail, cut to 63 characters.
  [[gnu::format(printf, 2, 3)]] static UploadVerdict refuse(std::int8_t reason, const char* format, ...);
};

/// Fills `map` (cleared first; its capacity bounds the count) with the markers of a decoded upload and
/// sets its version to upload.version. Each marker is checked on its own (a known kind and dictionary,
/// checkMarker's rules, a quaternion with w >= 0 as map_marker_t says) and against the others (unique
/// (kind, dictionary, id)). The first broken rule gives the verdict: REASON_INVALID_VALUES,
/// REASON_DUPLICATE_MARKER or REASON_TOO_LARGE (more markers than `map` holds); `map` then holds no
/// meaningful content. A marker whose covariance is all zeros is taken as one without covariance.
/// Allocates nothing.
UploadVerdict markerMapFromUpload(const map_upload_t& upload, MarkerMap* map);

}  // namespace fidpose::node
