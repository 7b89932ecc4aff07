// Expected failures travel as values (STYLE.md §6): a Result<T> holds either
// a T or an Error whose message is already the one line a user should read,
// in the form "FILE:LINE: problem" (LINE omitted where it means nothing).
// Broken internal contracts are asserts, not Results.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace subdisp {

struct Error {
    std::string message;
};

// Builds "file:line: what" (or "file: what" when line <= 0).
inline Error makeError(const std::string& file, int line, const std::string& what) {
    if (line > 0) return Error{file + ":" + std::to_string(line) + ": " + what};
    if (!file.empty()) return Error{file + ": " + what};
    return Error{what};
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
