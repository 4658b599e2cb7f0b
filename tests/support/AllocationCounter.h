#pragma once

// Counts every operator new of the test executable that includes this
// header (once, in one .cpp file), so a test can check that a path
// allocates nothing: compare allocationCount() before and after.

#include <atomic>
#include <cstdlib>
#include <new>

namespace reloki::test {

inline std::atomic<long> &allocationCounter()
{
    static std::atomic<long> count{0};
    return count;
}

inline long allocationCount() { return allocationCounter().load(); }

} // namespace reloki::test

void *operator new(std::size_t size)
{
    ++reloki::test::allocationCounter();
    if (void *p = std::malloc(size ? size : 1))
        return p;
    throw std::bad_alloc();
}
void operator delete(void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
