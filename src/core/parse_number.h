// Number tokens of the text mesh readers (OBJ, ASCII PLY and OFF): the whole
// token or nothing, locale-independent (std::from_chars), a leading '+'
// allowed.
#pragma once

#include <charconv>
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

}  // namespace subdisp
