// SPDX-License-Identifier: Apache-2.0
#include "firmware/map/upload_map.hpp"

#include <cstdarg>
#include <cstdio>

#include "fidpose/map_ack_t.hpp"

namespace fidpose::node {
namespace {

UploadVerdict markerFault(std::size_t index, const map_marker_t& m, const char* field, const char* reason) {
  return UploadVerdict::refuse(map_ack_t::REASON_INVALID_VALUES, "marker %zu (id %d): %s: %s", index,
                               static_cast<int>(m.id), field, reason);
}

}  // namespace

UploadVerdict UploadVerdict::refuse(std::int8_t reason, const char* format, ...) {
  UploadVerdict verdict;
  verdict.reason = reason;
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(verdict.text, sizeof(verdict.text), format, args);
  va_end(args);
  return verdict;
}

UploadVerdict markerMapFromUpload(const map_upload_t& upload, MarkerMap* map) {
  map->clear();
  if (upload.num_markers < 0 || static_cast<std::size_t>(upload.num_markers) > upload.markers.size()) {
    return UploadVerdict::refuse(map_ack_t::REASON_MALFORMED, "num_markers disagrees with the markers");
  }
  if (static_cast<std::size_t>(upload.num_markers) > map->capacity()) {
    return UploadVerdict::refuse(map_ack_t::REASON_TOO_LARGE, "%d markers, the node holds at most %zu",
                                 static_cast<int>(upload.num_markers), map->capacity());
  }
  if (upload.version <= 0) {
    return UploadVerdict::refuse(map_ack_t::REASON_INVALID_VALUES, "version %d: must be > 0",
                                 static_cast<int>(upload.version));
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(upload.num_markers); ++i) {
    const map_marker_t& in = upload.markers[i];
    MapMarker m;
    m.id = in.id;
    if (in.kind == map_marker_t::KIND_DICTIONARY) {
      if (in.dictionary < 0 || in.dictionary >= kDictionaryCount) {
        return markerFault(i, in, "dictionary", "not a known dictionary");
      }
      m.kind = MarkerKind::kDictionary;
      m.dictionary = static_cast<DictionaryId>(in.dictionary);
    } else if (in.kind == map_marker_t::KIND_DOTS) {
      if (in.dictionary != -1) return markerFault(i, in, "dictionary", "must be -1 for a dot marker");
      m.kind = MarkerKind::kDots;
    } else {
      return markerFault(i, in, "kind", "not a known KIND_* value");
    }
    m.side_m = in.side_m;
    m.t_T_M = Eigen::Vector3d(in.t_T_M_m[0], in.t_T_M_m[1], in.t_T_M_m[2]);
    m.q_T_M = Eigen::Quaterniond(in.q_T_M_wxyz[0], in.q_T_M_wxyz[1], in.q_T_M_wxyz[2], in.q_T_M_wxyz[3]);
    // Any element that is not +0.0 (a NaN included) makes it a covariance, which checkMarker then checks.
    for (int k = 0; k < 36; ++k) {
      m.cov_T_M(k / 6, k % 6) = in.cov_T_M[k];
      if (!(in.cov_T_M[k] == 0.0)) m.has_covariance = true;
    }
    const MarkerFault fault = checkMarker(m);
    if (!fault.ok()) return markerFault(i, in, fault.field, fault.reason);
    if (in.q_T_M_wxyz[0] < 0.0) return markerFault(i, in, "q_wxyz", "w must be >= 0");
    const Status added = map->add(m);
    if (added.code == StatusCode::kCapacityExceeded) {
      return UploadVerdict::refuse(map_ack_t::REASON_TOO_LARGE, "marker %zu: over the node's map capacity",
                                   i);
    }
    if (!added.ok()) {
      return UploadVerdict::refuse(map_ack_t::REASON_DUPLICATE_MARKER, "marker %zu (id %d): %s", i,
                                   static_cast<int>(in.id), added.detail);
    }
  }
  if (!map->setVersion(upload.version).ok() || !map->setName("uploaded").ok()) {
    return UploadVerdict::refuse(map_ack_t::REASON_INVALID_VALUES, "version or name refused by the map");
  }
  return {};
}

}  // namespace fidpose::node
