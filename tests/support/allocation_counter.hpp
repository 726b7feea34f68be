#pragma once
// Counts the global allocations of a test program, to prove that real-time code does not
// allocate. allocation_counter.cpp replaces the global operator new/delete; it is linked into a
// test program as soon as the program calls allocations().
namespace mpcue::test_support {

/// Global operator new calls in this program so far, and malloc/realloc calls where
/// counts_malloc() (Eigen's dynamic matrices allocate with std::malloc).
long allocations();

/// Whether malloc and realloc are counted too: with glibc, except under AddressSanitizer.
bool counts_malloc();

}  // namespace mpcue::test_support
