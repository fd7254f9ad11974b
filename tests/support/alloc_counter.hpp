// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace fidpose::test {

/// Heap allocations (operator new of any form, malloc, calloc, realloc, aligned_alloc, posix_memalign)
/// made by this process since start. Linking fidpose_alloc_counter replaces the global allocators.
std::uint64_t allocationCount();

/// True when the counting allocator is linked in (always, once fidpose_alloc_counter is linked).
bool allocationCountingActive();

/// True when malloc and its kin are counted as well as operator new: false under AddressSanitizer, which
/// owns malloc (there only C++ allocations are counted).
bool mallocCounted();

/// Counts allocations made while it lives.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) {}
  [[nodiscard]] std::uint64_t count() const { return allocationCount() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace fidpose::test
