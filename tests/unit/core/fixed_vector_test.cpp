// SPDX-License-Identifier: Apache-2.0
#include "core/fixed_vector.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <numeric>
#include <utility>

#include "core/geometry2d.hpp"

namespace fidpose {

TEST_CASE("FixedVector stores up to its capacity and refuses the rest", "[core]") {
  FixedVector<int> v(3);
  REQUIRE(v.capacity() == 3);
  CHECK(v.empty());
  CHECK_FALSE(v.full());
  CHECK(v.size() == 0);

  SECTION("push fills it in order") {
    CHECK(v.push(10));
    CHECK(v.push(20));
    CHECK(v.push(30));
    CHECK(v.full());
    REQUIRE(v.size() == 3);
    CHECK(v[0] == 10);
    CHECK(v[1] == 20);
    CHECK(v[2] == 30);
    CHECK(v.back() == 30);
  }
  SECTION("push on a full vector returns false and changes nothing") {
    for (int i = 0; i < 3; ++i) REQUIRE(v.push(i));
    CHECK_FALSE(v.push(99));
    CHECK(v.size() == 3);
    CHECK(v.back() == 2);
    CHECK(std::accumulate(v.begin(), v.end(), 0) == 0 + 1 + 2);
  }
  SECTION("emplace returns a value-initialised element, then null when full") {
    int* a = v.emplace();
    REQUIRE(a != nullptr);
    CHECK(*a == 0);
    *a = 7;
    REQUIRE(v.emplace() != nullptr);
    REQUIRE(v.emplace() != nullptr);
    CHECK(v.emplace() == nullptr);
    CHECK(v.size() == 3);
    CHECK(v[0] == 7);
  }
  SECTION("clear, popBack and truncate shrink without touching capacity") {
    for (int i = 0; i < 3; ++i) REQUIRE(v.push(i));
    v.popBack();
    CHECK(v.size() == 2);
    CHECK(v.back() == 1);
    v.truncate(1);
    CHECK(v.size() == 1);
    CHECK(v[0] == 0);
    v.clear();
    CHECK(v.empty());
    CHECK(v.capacity() == 3);
    CHECK(v.push(5));  // reusable after clear
    CHECK(v[0] == 5);
  }
  SECTION("resizeUninitialized exposes storage up to the capacity") {
    v.resizeUninitialized(3);
    CHECK(v.size() == 3);
    CHECK(v.full());
    v.data()[1] = 42;
    CHECK(v[1] == 42);
  }
  SECTION("iteration covers exactly the stored elements") {
    REQUIRE(v.push(1));
    REQUIRE(v.push(2));
    CHECK(v.end() - v.begin() == 2);
    const FixedVector<int>& cv = v;
    CHECK(cv.end() - cv.begin() == 2);
    CHECK(cv.data() == v.data());
  }
}

TEST_CASE("FixedVector of capacity zero is always full", "[core]") {
  SECTION("default-constructed") {
    FixedVector<double> v;
    CHECK(v.capacity() == 0);
    CHECK(v.empty());
    CHECK(v.full());
    CHECK_FALSE(v.push(1.0));
    CHECK(v.emplace() == nullptr);
    CHECK(v.begin() == v.end());
  }
  SECTION("allocated with zero") {
    FixedVector<double> v(0);
    CHECK(v.data() == nullptr);
    CHECK_FALSE(v.push(1.0));
  }
}

TEST_CASE("FixedVector::allocate resets size and capacity", "[core]") {
  FixedVector<Point2> v(2);
  REQUIRE(v.push({1.0, 2.0}));
  REQUIRE(v.push({3.0, 4.0}));
  REQUIRE(v.full());
  v.allocate(5);
  CHECK(v.capacity() == 5);
  CHECK(v.empty());
  for (int i = 0; i < 5; ++i) CHECK(v.push({double(i), -double(i)}));
  CHECK_FALSE(v.push({0.0, 0.0}));
  CHECK(v[4].x == 4.0);
  CHECK(v[4].y == -4.0);
}

TEST_CASE("FixedVector moves its storage without copying", "[core]") {
  FixedVector<std::uint16_t> a(4);
  REQUIRE(a.push(1));
  REQUIRE(a.push(2));
  const std::uint16_t* storage = a.data();

  FixedVector<std::uint16_t> b(std::move(a));
  CHECK(b.data() == storage);
  CHECK(b.size() == 2);
  CHECK(b.capacity() == 4);
  CHECK(b[1] == 2);

  FixedVector<std::uint16_t> c;
  c = std::move(b);
  CHECK(c.data() == storage);
  CHECK(c.size() == 2);
  CHECK(c.push(3));
  CHECK(c.push(4));
  CHECK_FALSE(c.push(5));
}

}  // namespace fidpose
