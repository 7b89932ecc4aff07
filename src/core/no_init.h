// A vector whose resize() leaves new elements default-initialised (for
// trivial types: not written) instead of value-initialising (zeroing) them.
// For buffers that are written in full before they are read: the output
// streams of a tessellation, the Tessellator's pools. Everything else about
// it is std::vector's.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace subdisp {

template <class T>
struct NoInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = NoInitAllocator<U>;
    };
    NoInitAllocator() = default;
    template <class U>
    NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};

template <class T>
using NoInitVector = std::vector<T, NoInitAllocator<T>>;

}  // namespace subdisp
