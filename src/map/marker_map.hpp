// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/status.hpp"
#include "dict/dictionary.hpp"
#include "dict/marker_kind.hpp"

namespace fidpose {

/// Largest accepted deviation of a marker rotation quaternion's norm from 1. Within it the quaternion is
/// normalised; beyond it the marker is refused.
inline constexpr double kQuaternionNormTolerance = 1e-6;

/// Largest |coordinate| of a marker's centre in a map file (marker_map_format.md), metres: a target is a
/// board, a mock-up or a platform, not a planet. The map reader refuses more.
inline constexpr double kMaxMapPositionM = 1e4;

/// Largest marker side in a map file, metres; sides are in (0, kMaxMapMarkerSideM].
inline constexpr double kMaxMapMarkerSideM = 100.0;

/// One marker of a target, in the target frame T (the marker map's frame).
///
/// Marker frame M (DESIGN.md): origin at the marker's centre, x right and y up as printed, z out of the
/// marker towards the viewer. The rotation is stored as a quaternion (not a matrix) so that a map written
/// to text and read back is bit-identical.
///
/// Example:
///   MapMarker m = MapMarker::coded(DictionaryId::DICT_6X6_250, 7, 0.05, T_T_M);
///   if (!map.add(m).ok()) { ... }
struct MapMarker {
  MarkerKind kind = MarkerKind::kDictionary;             ///< coded (dictionary) or dot marker
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;  ///< for kDictionary only
  int id = 0;           ///< dictionary id (kDictionary) or dot count 1..kMaxDots (kDots)
  double side_m = 0.0;  ///< L, metres: side of the black square
  Eigen::Vector3d t_T_M = Eigen::Vector3d::Zero();            ///< marker centre in T, metres
  Eigen::Quaterniond q_T_M = Eigen::Quaterniond::Identity();  ///< rotation R_T_M (unit; sign as given)
  /// True when cov_T_M holds the covariance of the marker pose (maps built by bundle adjustment).
  bool has_covariance = false;
  /// Covariance of T_T_M, 6x6, order [x y z rx ry rz] (DESIGN.md): position error t_true - t_hat in T
  /// (metres) and rotation vector of R_true * R_hat^T in T (radians). Zero when has_covariance is false.
  Eigen::Matrix<double, 6, 6> cov_T_M = Eigen::Matrix<double, 6, 6>::Zero();

  /// The pose of M in T: p_T = T_T_M * p_M.
  [[nodiscard]] Eigen::Isometry3d T_T_M() const;
  /// Sets t_T_M and q_T_M from a rigid transform (its linear part must be a rotation).
  void setPose(const Eigen::Isometry3d& T_T_M);

  /// A dictionary marker with the given id, side (metres) and pose in T; no covariance.
  static MapMarker coded(DictionaryId dictionary, int id, double side_m, const Eigen::Isometry3d& T_T_M);
  /// A dot marker with `dots` dots (its id), side (metres) and pose in T; no covariance.
  static MapMarker dotted(int dots, double side_m, const Eigen::Isometry3d& T_T_M);

  /// Exact (bitwise value) equality of every field; the covariance is compared only when present.
  bool operator==(const MapMarker& other) const;
};

/// The 4 corners of a marker of side `side_m` in its own frame M, metres, printed order TL, TR, BR, BL:
/// (-L/2, L/2, 0), (L/2, L/2, 0), (L/2, -L/2, 0), (-L/2, -L/2, 0).
std::array<Eigen::Vector3d, 4> markerCornersM(double side_m);

/// The 4 corners of `marker` in the target frame T, metres, printed order TL, TR, BR, BL.
std::array<Eigen::Vector3d, 4> markerCornersT(const MapMarker& marker);

/// A rule of the map schema that a marker breaks: the field at fault and why (static strings).
struct MarkerFault {
  const char* field = nullptr;   ///< "id", "dots", "side_m", "t_m", "q_wxyz" or "cov"; null when none
  const char* reason = nullptr;  ///< what is wrong, e.g. "must be a positive finite number"
  [[nodiscard]] bool ok() const { return field == nullptr; }
};

/// Checks one marker on its own (not against the others of a map): id within the dictionary, dot count
/// in 1..kMaxDots, side positive and finite, position finite, quaternion finite with norm within
/// kQuaternionNormTolerance of 1, covariance finite, symmetric and with a non-negative diagonal.
MarkerFault checkMarker(const MapMarker& marker);

/// A target's markers with a fixed capacity and an allocation-free lookup by (dictionary, id) or by dot
/// count. Storage is allocated once by init(); add(), find*(), clear() and swap() never allocate.
///
/// Ids are unique per dictionary and dot counts are unique (a dot marker's dot count is its id). Each
/// marker's corners in T are computed when it is added, so the frame path reads them without work.
///
/// Example:
///   MarkerMap map;
///   if (!map.init(1024).ok()) { ... }
///   map.add(MapMarker::coded(DictionaryId::DICT_6X6_250, 7, 0.05, T_T_M));
///   if (int i = map.find(DictionaryId::DICT_6X6_250, 7); i >= 0) use(map.cornersT(i));
class MarkerMap {
 public:
  static constexpr std::size_t kDefaultCapacity = 1024;  ///< a suggestion for init()
  static constexpr std::size_t kMaxCapacity = 1u << 20;  ///< largest capacity init() accepts
  static constexpr std::size_t kMaxNameLength = 63;      ///< bytes of name()
  static constexpr std::size_t kMaxFrameLength = 255;    ///< bytes of frame()

  /// An empty map without storage; call init() before use.
  MarkerMap() = default;
  MarkerMap(const MarkerMap&) = delete;
  MarkerMap& operator=(const MarkerMap&) = delete;
  MarkerMap(MarkerMap&&) noexcept = default;
  MarkerMap& operator=(MarkerMap&&) noexcept = default;

  /// Allocates room for `capacity` markers (1..kMaxCapacity) and empties the map (name, frame, version
  /// too). Init-time only. kInvalidArgument (and the map unchanged) for a capacity outside that range.
  Status init(std::size_t capacity);

  /// Removes every marker and resets name, frame and version; keeps the capacity.
  void clear();

  /// Adds a marker after checkMarker() (its quaternion normalised). kInvalidArgument for a marker that
  /// fails the check or whose (dictionary, id) / dot count is already in the map, kCapacityExceeded when
  /// full; the map is unchanged on failure. The detail names the rule.
  Status add(const MapMarker& marker);

  /// Sets the map's name (at most kMaxNameLength bytes of printable UTF-8: no control characters, no line
  /// separators, what a map file reads back unchanged); kInvalidArgument otherwise.
  Status setName(std::string_view name);
  /// Sets the description of the target frame T (at most kMaxFrameLength bytes, printable UTF-8 as a name).
  Status setFrame(std::string_view frame);
  /// Sets the map's version (>= 0, increased by whoever changes the map); kInvalidArgument if negative.
  Status setVersion(std::int64_t version);

  [[nodiscard]] std::string_view name() const { return {name_.data(), name_length_}; }
  [[nodiscard]] std::string_view frame() const { return {frame_.data(), frame_length_}; }
  [[nodiscard]] std::int64_t version() const { return version_; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }

  /// Marker `i` (0 <= i < size()), in the order they were added.
  [[nodiscard]] const MapMarker& marker(std::size_t i) const;
  /// T_T_M of marker `i`.
  [[nodiscard]] const Eigen::Isometry3d& poseT(std::size_t i) const;
  /// Corners of marker `i` in T, metres, printed order TL, TR, BR, BL.
  [[nodiscard]] const std::array<Eigen::Vector3d, 4>& cornersT(std::size_t i) const;

  /// Index of the dictionary marker (dictionary, id), or -1. O(log n), no allocation.
  [[nodiscard]] int find(DictionaryId dictionary, int id) const;
  /// Index of the dot marker with `dots` dots, or -1. O(log n), no allocation.
  [[nodiscard]] int findDots(int dots) const;
  /// Index of the marker a detection of that kind, dictionary and id refers to, or -1 (dictionary is
  /// ignored for kDots).
  [[nodiscard]] int find(MarkerKind kind, DictionaryId dictionary, int id) const;

  /// Exchanges contents and capacities with `other`; no allocation.
  void swap(MarkerMap& other) noexcept;
  /// Copies name, frame, version and markers of `other` into this map without allocating.
  /// kCapacityExceeded (this map unchanged) when other.size() > capacity().
  Status copyFrom(const MarkerMap& other);

  /// Same name, frame, version and markers (exact values, same order); capacities may differ.
  bool operator==(const MarkerMap& other) const;

 private:
  struct Entry {
    MapMarker marker;
    Eigen::Isometry3d T_T_M;
    std::array<Eigen::Vector3d, 4> corners_T;
  };
  struct IndexItem {
    std::uint32_t key;    ///< lookupKey() of the marker
    std::uint32_t index;  ///< into entries_
  };

  static std::uint32_t lookupKey(MarkerKind kind, DictionaryId dictionary, int id);
  [[nodiscard]] int findKey(std::uint32_t key) const;

  std::unique_ptr<Entry[]> entries_;
  std::unique_ptr<IndexItem[]> index_;  ///< size_ items sorted by key
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  std::array<char, kMaxNameLength + 1> name_{};
  std::size_t name_length_ = 0;
  std::array<char, kMaxFrameLength + 1> frame_{};
  std::size_t frame_length_ = 0;
  std::int64_t version_ = 0;
};

}  // namespace fidpose
