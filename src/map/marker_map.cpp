// SPDX-License-Identifier: Apache-2.0
#include "map/marker_map.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "dots/dot_layout.hpp"
#include "text/utf8.hpp"

namespace fidpose {
namespace {

// A quaternion whose norm is this close to 1 is kept as it is, so that normalising, writing and reading
// back a quaternion does not change its bits again (a normalised quaternion's norm is within ~2 eps of 1).
constexpr double kUnitNormSlack = 8.0 * std::numeric_limits<double>::epsilon();

}  // namespace

Eigen::Isometry3d MapMarker::T_T_M() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q_T_M.toRotationMatrix();
  T.translation() = t_T_M;
  return T;
}

void MapMarker::setPose(const Eigen::Isometry3d& T) {
  t_T_M = T.translation();
  q_T_M = Eigen::Quaterniond(T.rotation());
}

MapMarker MapMarker::coded(DictionaryId dictionary, int id, double side_m, const Eigen::Isometry3d& T) {
  MapMarker m;
  m.kind = MarkerKind::kDictionary;
  m.dictionary = dictionary;
  m.id = id;
  m.side_m = side_m;
  m.setPose(T);
  return m;
}

MapMarker MapMarker::dotted(int dots, double side_m, const Eigen::Isometry3d& T) {
  MapMarker m;
  m.kind = MarkerKind::kDots;
  m.id = dots;
  m.side_m = side_m;
  m.setPose(T);
  return m;
}

bool MapMarker::operator==(const MapMarker& o) const {
  if (kind != o.kind || id != o.id || side_m != o.side_m || t_T_M != o.t_T_M ||
      q_T_M.coeffs() != o.q_T_M.coeffs() || has_covariance != o.has_covariance) {
    return false;
  }
  if (kind == MarkerKind::kDictionary && dictionary != o.dictionary) return false;
  return !has_covariance || cov_T_M == o.cov_T_M;
}

std::array<Eigen::Vector3d, 4> markerCornersM(double side_m) {
  const double h = 0.5 * side_m;
  return {Eigen::Vector3d(-h, h, 0.0), Eigen::Vector3d(h, h, 0.0), Eigen::Vector3d(h, -h, 0.0),
          Eigen::Vector3d(-h, -h, 0.0)};
}

std::array<Eigen::Vector3d, 4> markerCornersT(const MapMarker& marker) {
  const Eigen::Isometry3d T = marker.T_T_M();
  std::array<Eigen::Vector3d, 4> corners = markerCornersM(marker.side_m);
  for (Eigen::Vector3d& c : corners) c = T * c;
  return corners;
}

// The two bounds as checkMarker's reasons state them.
static_assert(kMaxMapMarkerSideM == 100.0 && kMaxMapPositionM == 1e4);

MarkerFault checkMarker(const MapMarker& m) {
  if (m.kind == MarkerKind::kDictionary) {
    const int k = static_cast<int>(m.dictionary);
    if (k < 0 || k >= kDictionaryCount) return {"dictionary", "is not a known dictionary"};
    if (m.id < 0 || m.id >= dictionary(m.dictionary).marker_count) {
      return {"id", "is outside the dictionary's ids"};
    }
  } else if (m.kind == MarkerKind::kDots) {
    if (m.id < 1 || m.id > kMaxDots) return {"dots", "must be a dot count from 1 to 9"};
  } else {
    return {"kind", "is not a known marker kind"};
  }
  if (!std::isfinite(m.side_m) || m.side_m <= 0.0) return {"side_m", "must be a positive finite number"};
  if (m.side_m > kMaxMapMarkerSideM) return {"side_m", "must be at most 100 m"};
  if (!m.t_T_M.allFinite()) return {"t_m", "must hold finite numbers"};
  if (m.t_T_M.cwiseAbs().maxCoeff() > kMaxMapPositionM) return {"t_m", "must be within +-10000 m"};
  if (!m.q_T_M.coeffs().allFinite()) return {"q_wxyz", "must hold finite numbers"};
  if (std::abs(m.q_T_M.norm() - 1.0) > kQuaternionNormTolerance) {
    return {"q_wxyz", "must be a unit quaternion (norm within 1e-6 of 1)"};
  }
  if (m.has_covariance) {
    const auto& c = m.cov_T_M;
    if (!c.allFinite()) return {"cov", "must hold finite numbers"};
    if ((c.diagonal().array() < 0.0).any()) return {"cov", "must have a non-negative diagonal"};
    const double scale = c.cwiseAbs().maxCoeff();
    if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return {"cov", "must be symmetric"};
  }
  return {};
}

Status MarkerMap::init(std::size_t capacity) {
  if (capacity == 0 || capacity > kMaxCapacity) {
    return Status::failure(StatusCode::kInvalidArgument, "map capacity must be 1 .. 2^20 markers");
  }
  entries_.reset(new Entry[capacity]);
  index_.reset(new IndexItem[capacity]);
  capacity_ = capacity;
  clear();
  return Status::success();
}

void MarkerMap::clear() {
  size_ = 0;
  name_length_ = 0;
  name_[0] = '\0';
  frame_length_ = 0;
  frame_[0] = '\0';
  version_ = 0;
}

std::uint32_t MarkerMap::lookupKey(MarkerKind kind, DictionaryId dictionary, int id) {
  // Dot markers share one key space whatever their dictionary field says; ids fit in 16 bits (the
  // largest dictionary has 2320 ids, dot counts are 1..9).
  const std::uint32_t dict = kind == MarkerKind::kDots ? 0xffu : static_cast<std::uint32_t>(dictionary);
  return (dict << 16) | (static_cast<std::uint32_t>(id) & 0xffffu);
}

int MarkerMap::findKey(std::uint32_t key) const {
  const IndexItem* first = index_.get();
  const IndexItem* last = first + size_;
  const IndexItem* it =
      std::lower_bound(first, last, key, [](const IndexItem& a, std::uint32_t k) { return a.key < k; });
  if (it == last || it->key != key) return -1;
  return static_cast<int>(it->index);
}

Status MarkerMap::add(const MapMarker& marker) {
  const MarkerFault fault = checkMarker(marker);
  if (!fault.ok()) return Status::failure(StatusCode::kInvalidArgument, fault.reason);
  const std::uint32_t key = lookupKey(marker.kind, marker.dictionary, marker.id);
  if (findKey(key) >= 0) {
    return Status::failure(StatusCode::kInvalidArgument, marker.kind == MarkerKind::kDots
                                                             ? "dot count already in the map"
                                                             : "dictionary id already in the map");
  }
  if (size_ >= capacity_) return Status::failure(StatusCode::kCapacityExceeded, "map is full");

  Entry& e = entries_[size_];
  e.marker = marker;
  if (e.marker.kind == MarkerKind::kDots) e.marker.dictionary = DictionaryId::DICT_6X6_250;
  if (!e.marker.has_covariance) e.marker.cov_T_M.setZero();
  if (std::abs(e.marker.q_T_M.norm() - 1.0) > kUnitNormSlack) e.marker.q_T_M.normalize();
  e.T_T_M = e.marker.T_T_M();
  e.corners_T = markerCornersT(e.marker);

  IndexItem* first = index_.get();
  IndexItem* pos = std::lower_bound(first, first + size_, key,
                                    [](const IndexItem& a, std::uint32_t k) { return a.key < k; });
  std::move_backward(pos, first + size_, first + size_ + 1);
  *pos = IndexItem{key, static_cast<std::uint32_t>(size_)};
  ++size_;
  return Status::success();
}

Status MarkerMap::setName(std::string_view name) {
  if (name.size() > kMaxNameLength) return Status::failure(StatusCode::kInvalidArgument, "name is too long");
  if (!printableUtf8(name)) {
    return Status::failure(StatusCode::kInvalidArgument, "name holds control characters or invalid UTF-8");
  }
  std::memcpy(name_.data(), name.data(), name.size());
  name_[name.size()] = '\0';
  name_length_ = name.size();
  return Status::success();
}

Status MarkerMap::setFrame(std::string_view frame) {
  if (frame.size() > kMaxFrameLength) {
    return Status::failure(StatusCode::kInvalidArgument, "frame description is too long");
  }
  if (!printableUtf8(frame)) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "frame description holds control characters or invalid UTF-8");
  }
  std::memcpy(frame_.data(), frame.data(), frame.size());
  frame_[frame.size()] = '\0';
  frame_length_ = frame.size();
  return Status::success();
}

Status MarkerMap::setVersion(std::int64_t version) {
  if (version < 0) return Status::failure(StatusCode::kInvalidArgument, "version must not be negative");
  version_ = version;
  return Status::success();
}

const MapMarker& MarkerMap::marker(std::size_t i) const {
  assert(i < size_);
  return entries_[i].marker;
}

const Eigen::Isometry3d& MarkerMap::poseT(std::size_t i) const {
  assert(i < size_);
  return entries_[i].T_T_M;
}

const std::array<Eigen::Vector3d, 4>& MarkerMap::cornersT(std::size_t i) const {
  assert(i < size_);
  return entries_[i].corners_T;
}

int MarkerMap::find(DictionaryId dictionary, int id) const {
  if (id < 0 || id > 0xffff) return -1;
  return findKey(lookupKey(MarkerKind::kDictionary, dictionary, id));
}

int MarkerMap::findDots(int dots) const {
  if (dots < 1 || dots > kMaxDots) return -1;
  return findKey(lookupKey(MarkerKind::kDots, DictionaryId::DICT_6X6_250, dots));
}

int MarkerMap::find(MarkerKind kind, DictionaryId dictionary, int id) const {
  return kind == MarkerKind::kDots ? findDots(id) : find(dictionary, id);
}

void MarkerMap::swap(MarkerMap& other) noexcept {
  std::swap(entries_, other.entries_);
  std::swap(index_, other.index_);
  std::swap(capacity_, other.capacity_);
  std::swap(size_, other.size_);
  std::swap(name_, other.name_);
  std::swap(name_length_, other.name_length_);
  std::swap(frame_, other.frame_);
  std::swap(frame_length_, other.frame_length_);
  std::swap(version_, other.version_);
}

Status MarkerMap::copyFrom(const MarkerMap& other) {
  if (this == &other) return Status::success();
  if (other.size_ > capacity_) {
    return Status::failure(StatusCode::kCapacityExceeded, "source map has more markers than this capacity");
  }
  std::copy(other.entries_.get(), other.entries_.get() + other.size_, entries_.get());
  std::copy(other.index_.get(), other.index_.get() + other.size_, index_.get());
  size_ = other.size_;
  name_ = other.name_;
  name_length_ = other.name_length_;
  frame_ = other.frame_;
  frame_length_ = other.frame_length_;
  version_ = other.version_;
  return Status::success();
}

bool MarkerMap::operator==(const MarkerMap& other) const {
  if (name() != other.name() || frame() != other.frame() || version_ != other.version_ ||
      size_ != other.size_) {
    return false;
  }
  for (std::size_t i = 0; i < size_; ++i) {
    if (!(entries_[i].marker == other.entries_[i].marker)) return false;
  }
  return true;
}

}  // namespace fidpose
