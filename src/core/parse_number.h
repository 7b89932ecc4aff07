// Number tokens of the text mesh readers (OBJ, ASCII PLY and OFF): the whole
// token or nothing, locale-independent (std::from_chars), a leading '+'
// allowed.
#pragma once

#include <charconv>
#include <climits>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>

namespace subdisp {

inline bool parseDouble(std::string_view t, double& out) {
    if (t.empty()) return false;
    const char* b = t.data();
    const char* e = b + t.size();
    if (*b == '+') ++b;  // from_chars rejects a leading '+'
    auto r = std::from_chars(b, e, out);
    if (r.ptr != e) return false;
    // A number beyond double's range is still a number: 1e-400 is 0 (or a
    // subnormal), 1e999 is infinite (which validate() reports as such).
    if (r.ec == std::errc::result_out_of_range) {
        out = std::strtod(std::string(b, e).c_str(), nullptr);
        return true;
    }
    return r.ec == std::errc();
}

inline bool parseInt(std::string_view t, long long& out) {
    if (t.empty()) return false;
    const char* b = t.data();
    const char* e = b + t.size();
    if (*b == '+') ++b;
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e;
}

// "WxH" (or "WXH"): two whole integers. A side of digits too large for long
// long saturates, so that it is reported as out of range, not as malformed
// (sscanf's %d wrapped 4294967456 around to 160).
inline bool parseSize(std::string_view t, long long& w, long long& h) {
    const size_t x = t.find_first_of("xX");
    if (x == std::string_view::npos) return false;
    auto side = [](std::string_view d, long long& v) {
        if (parseInt(d, v)) return true;
        const bool negative = !d.empty() && d[0] == '-';
        if (!d.empty() && (d[0] == '+' || d[0] == '-')) d.remove_prefix(1);
        if (d.empty() || d.find_first_not_of("0123456789") != std::string_view::npos) return false;
        v = negative ? LLONG_MIN : LLONG_MAX;
        return true;
    };
    return side(t.substr(0, x), w) && side(t.substr(x + 1), h);
}

}  // namespace subdisp
