// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cassert>
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>

namespace fidpose {

/// A vector whose capacity is fixed when it is created (`reserve` once, at init) and never grows.
/// `push` on a full vector returns false and stores nothing: running out is a defined outcome.
/// Elements must be trivially copyable and destructible (plain data of the frame path).
template <typename T>
class FixedVector {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "FixedVector holds plain data only");

 public:
  FixedVector() = default;
  explicit FixedVector(std::size_t capacity) { allocate(capacity); }
  FixedVector(const FixedVector&) = delete;
  FixedVector& operator=(const FixedVector&) = delete;
  FixedVector(FixedVector&&) noexcept = default;
  FixedVector& operator=(FixedVector&&) noexcept = default;

  /// Allocates storage for `capacity` elements and empties the vector. Init-time only.
  void allocate(std::size_t capacity) {
    data_.reset(capacity ? new T[capacity] : nullptr);
    capacity_ = capacity;
    size_ = 0;
  }

  /// Appends `value`; false (and nothing stored) when full.
  bool push(const T& value) {
    if (size_ >= capacity_) return false;
    data_[size_++] = value;
    return true;
  }
  /// Appends a default element and returns it, or null when full.
  T* emplace() {
    if (size_ >= capacity_) return nullptr;
    data_[size_] = T{};
    return &data_[size_++];
  }
  void clear() { size_ = 0; }
  void popBack() {
    assert(size_ > 0);
    --size_;
  }
  /// Shrinks to `n` elements (n <= size()).
  void truncate(std::size_t n) {
    assert(n <= size_);
    size_ = n;
  }
  /// Sets the size to `n` (n <= capacity()); new elements keep whatever the storage held.
  void resizeUninitialized(std::size_t n) {
    assert(n <= capacity_);
    size_ = n;
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == capacity_; }

  T& operator[](std::size_t i) {
    assert(i < size_);
    return data_[i];
  }
  const T& operator[](std::size_t i) const {
    assert(i < size_);
    return data_[i];
  }
  T& back() { return (*this)[size_ - 1]; }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T* begin() { return data_.get(); }
  T* end() { return data_.get() + size_; }
  const T* begin() const { return data_.get(); }
  const T* end() const { return data_.get() + size_; }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
};

}  // namespace fidpose
