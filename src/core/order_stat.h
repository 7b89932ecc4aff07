// Order statistics of float values held in many separate arrays, without
// gathering them into one: the error measurement keeps its samples per face
// (or per worker), tens of millions of them, and a copy for
// std::nth_element was the largest block of a fine tessellation's peak
// memory.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace subdisp {

// An order-preserving 32-bit key of a float: a < b (as floats, neither a
// NaN) implies key(a) < key(b); -0 sorts just below +0.
inline uint32_t floatOrderKey(float x) {
    const uint32_t b = std::bit_cast<uint32_t>(x);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
inline float floatFromOrderKey(uint32_t k) {
    return std::bit_cast<float>((k & 0x80000000u) ? (k & 0x7fffffffu) : ~k);
}

// The k-th smallest (0-based) of all values visited by forEachPart, the
// value std::nth_element would leave at position k of their concatenation.
// forEachPart(visit) must call visit(std::span<const float>) for every
// part, the same parts both times it is called; k must be below the total
// count (else 0 is returned). Two counting passes over the values' keys
// (their high 16 bits, then the low 16 bits of those in the bucket that
// holds rank k): exact, O(n) time and 512 KiB of counters whatever the
// count, no copy. NaNs are not values here: they count as the largest.
template <class ForEachPart>
float kthSmallest(ForEachPart&& forEachPart, size_t k) {
    auto count = std::make_unique<std::array<uint64_t, 65536>>();  // value-initialised: zeros
    std::array<uint64_t, 65536>& c = *count;
    forEachPart([&](std::span<const float> part) {
        for (float x : part) ++c[floatOrderKey(x) >> 16];
    });
    uint64_t below = 0;
    uint32_t high = 0;
    for (;; ++high) {
        if (high == 65536) return 0.f;  // fewer than k + 1 values
        if (below + c[high] > k) break;
        below += c[high];
    }
    c.fill(0);
    forEachPart([&](std::span<const float> part) {
        for (float x : part) {
            const uint32_t key = floatOrderKey(x);
            if ((key >> 16) == high) ++c[key & 0xffffu];
        }
    });
    uint32_t low = 0;
    for (; low < 65535; ++low) {
        if (below + c[low] > k) break;
        below += c[low];
    }
    return floatFromOrderKey((high << 16) | low);
}

// The rank of the q-quantile (0 < q <= 1) among n values the way the
// measurement reports it: the ceil(q n)-th smallest, 0-based, at most n - 1.
inline size_t quantileRank(size_t n, double q) {
    const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
    return std::min(n - 1, k == 0 ? 0 : k - 1);
}

// Floats appended in blocks of fixed size: no reallocation and copy as it
// grows, at most one block of slack, and its blocks visited as spans.
class FloatChunks {
public:
    static constexpr size_t kBlock = size_t(1) << 18;  // 1 MiB
    void push_back(float x) {
        if (blocks_.empty() || blocks_.back().size() == kBlock) {
            blocks_.emplace_back();
            blocks_.back().reserve(kBlock);
        }
        blocks_.back().push_back(x);
        ++size_;
    }
    size_t size() const { return size_; }
    template <class Visit>
    void forEachPart(Visit&& visit) const {
        for (const std::vector<float>& b : blocks_) visit(std::span<const float>(b));
    }

private:
    std::vector<std::vector<float>> blocks_;
    size_t size_ = 0;
};

}  // namespace subdisp
