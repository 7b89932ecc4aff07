// Expected failures travel as values (STYLE.md §6): a Result<T> holds either
// a T or an Error whose message is already the one line a user should read,
// in the form "FILE:LINE: problem" (LINE omitted where it means nothing).
// Broken internal contracts are asserts, not Results.
#pragma once

#include <cassert>
#include <cstdio>
#include <string>
#include <utility>
#include <variant>

namespace subdisp {

struct Error {
    std::string message;
};

// The message with its control characters, and any byte that is not part
// of a well-formed UTF-8 sequence, written as escapes (\n, \t, \xNN), so
// that a name quoted from the input -- a JSON key or a path holding a
// newline or a stray 0xff -- cannot break the one-line, readable contract;
// other well-formed UTF-8 (a path named "modèle.obj") passes unchanged.
inline std::string escapeControls(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    static const char* hex = "0123456789abcdef";
    auto escape = [&](unsigned char c) {
        switch (c) {
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            default: out += "\\x"; out += hex[c >> 4]; out += hex[c & 15];
        }
    };
    // The length of the well-formed UTF-8 sequence at i (0: none).
    auto sequence = [&](size_t i) -> size_t {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        size_t n = 0;
        unsigned char lo = 0x80, hi = 0xbf;  // the second byte's range
        if (c >= 0xc2 && c <= 0xdf) n = 2;
        else if (c >= 0xe0 && c <= 0xef) n = 3, lo = c == 0xe0 ? 0xa0 : 0x80, hi = c == 0xed ? 0x9f : 0xbf;
        else if (c >= 0xf0 && c <= 0xf4) n = 4, lo = c == 0xf0 ? 0x90 : 0x80, hi = c == 0xf4 ? 0x8f : 0xbf;
        if (!n || i + n > s.size()) return 0;
        for (size_t k = 1; k < n; ++k) {
            const unsigned char b = static_cast<unsigned char>(s[i + k]);
            if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xbf)) return 0;
        }
        return n;
    };
    for (size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            if (c >= 0x20 && c != 0x7f) out += static_cast<char>(c);
            else escape(c);
            ++i;
        } else if (size_t n = sequence(i)) {
            // C1 controls (U+0080-U+009F), the line and paragraph separators
            // and the bidirectional overrides and isolates would still
            // break or reorder the line: escaped byte by byte.
            const unsigned char b1 = static_cast<unsigned char>(s[i + 1]);
            const unsigned char b2 = n > 2 ? static_cast<unsigned char>(s[i + 2]) : 0;
            const bool hidden = (c == 0xc2 && b1 <= 0x9f) ||
                                (c == 0xe2 && b1 == 0x80 && b2 >= 0xa8 && b2 <= 0xae) ||
                                (c == 0xe2 && b1 == 0x81 && b2 >= 0xa6 && b2 <= 0xa9);
            if (hidden)
                for (size_t k = 0; k < n; ++k) escape(static_cast<unsigned char>(s[i + k]));
            else
                out.append(s, i, n);
            i += n;
        } else {
            escape(c);
            ++i;
        }
    }
    return out;
}

// A number as messages quote it (%g: 1e+39, 0.05).
inline std::string formatNumber(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

// Builds "file:line: what" (or "file: what" when line <= 0), one line.
inline Error makeError(const std::string& file, int line, const std::string& what) {
    if (line > 0) return Error{escapeControls(file + ":" + std::to_string(line) + ": " + what)};
    if (!file.empty()) return Error{escapeControls(file + ": " + what)};
    return Error{escapeControls(what)};
}
inline Error makeError(const std::string& file, const std::string& what) {
    return makeError(file, 0, what);
}

template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : v_(std::move(value)) {}            // NOLINT: implicit by design
    Result(Error error) : v_(std::move(error)) {}        // NOLINT
    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() & { assert(ok()); return std::get<0>(v_); }
    const T& value() const& { assert(ok()); return std::get<0>(v_); }
    T&& value() && { assert(ok()); return std::get<0>(std::move(v_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const Error& error() const { assert(!ok()); return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

// Result for operations that produce nothing but may fail.
struct Ok {};
using Status = Result<Ok>;
inline Status okStatus() { return Ok{}; }

}  // namespace subdisp
