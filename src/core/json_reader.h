// Typed reading of the project's JSON inputs (scene files, benchmark
// suites): every field by its type and range, unknown keys refused, the
// first problem kept as the one error line, "FILE: 'where.key' ...".
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "core/input_file.h"
#include "core/result.h"

namespace subdisp {

// The file parsed as JSON (comments allowed). nlohmann gives "[json.exception.
// parse_error.101] parse error at line L, column C: ..." or, for a number
// beyond double (1e999), "[json.exception.out_of_range.406] number overflow
// parsing '1e999'" -- not a parse_error (found by tests/fuzz/fuzz_scene):
// either becomes "FILE: invalid JSON: ..." without the bracketed prefix.
//
// A key given twice in one object is refused ("FILE: duplicate key
// 'camera.fov'"): nlohmann keeps the last, so a scene with two "tolerance"
// lines ran with the second and said nothing.
namespace detail {
class DuplicateKeyCheck {
public:
    struct Found {
        std::string path;  // 'scenes[1].views[0].fov'
    };
    // Scene and suite files nest a few levels; a file nested deeper than
    // this is refused as it is read (40,000 levels took 10 s and 3 GB: each
    // level keeps its path).
    static constexpr int kMaxDepth = 64;
    struct TooDeep {};
    bool operator()(int, nlohmann::json::parse_event_t e, nlohmann::json& parsed) {
        using E = nlohmann::json::parse_event_t;
        switch (e) {
        case E::object_start:
        case E::array_start:
            if (stack_.size() >= kMaxDepth) throw TooDeep{};
            stack_.push_back({e == E::array_start, childPath(), {}, {}, 0});
            break;
        case E::key: {
            Frame& f = stack_.back();
            f.key = parsed.get<std::string>();
            if (!f.keys.insert(f.key).second) throw Found{childPath()};
            break;
        }
        case E::object_end:
        case E::array_end:
            stack_.pop_back();
            elementDone();
            break;
        case E::value: elementDone(); break;
        }
        return true;
    }

private:
    struct Frame {
        bool array;
        std::string path;
        std::set<std::string> keys;  // an object's keys so far
        std::string key;             // ... and the last one
        size_t count;                // an array's elements so far
    };
    std::string childPath() const {
        if (stack_.empty()) return {};
        const Frame& f = stack_.back();
        if (f.array) return f.path + "[" + std::to_string(f.count) + "]";
        return f.path.empty() ? f.key : f.path + "." + f.key;
    }
    void elementDone() {
        if (!stack_.empty() && stack_.back().array) ++stack_.back().count;
    }
    std::vector<Frame> stack_;
};
}  // namespace detail

inline Result<nlohmann::json> parseJsonFile(const std::string& path) {
    if (Status s = checkInputFile(path); !s) return s.error();
    std::ifstream in(path);
    if (!in) return makeError(path, "cannot open file");
    detail::DuplicateKeyCheck check;
    try {
        return nlohmann::json::parse(
            in, [&check](int depth, nlohmann::json::parse_event_t e, nlohmann::json& j) { return check(depth, e, j); },
            true, /*ignore_comments=*/true);
    } catch (const detail::DuplicateKeyCheck::Found& d) {
        return makeError(path, "duplicate key '" + d.path + "'");
    } catch (const detail::DuplicateKeyCheck::TooDeep&) {
        return makeError(path, "invalid JSON: nested more than " + std::to_string(detail::DuplicateKeyCheck::kMaxDepth) +
                                   " levels deep");
    } catch (const nlohmann::json::exception& e) {
        std::string w = e.what();
        size_t p = w.find("] ");
        return makeError(path, "invalid JSON: " + (p == std::string::npos ? w : w.substr(p + 2)));
    }
}

// The directory relative paths in `path` are resolved against.
inline std::filesystem::path directoryOf(const std::string& path) {
    std::error_code ec;  // absolute() throws when the working directory is gone
    std::filesystem::path abs = std::filesystem::absolute(path, ec);
    return (ec ? std::filesystem::path(path) : abs).parent_path();
}

// Each reader returns false once a problem is recorded in `err` (the first
// one stays); absent keys leave `out` as it is.
struct JsonReader {
    using json = nlohmann::json;
    std::string file;
    std::filesystem::path dir;  // relative paths are resolved against it
    std::optional<Error> err;   // the first problem
    const char* kind = "scene";  // for "a scene file must be an object"

    bool fail(const std::string& what) {
        if (!err) err = makeError(file, what);
        return false;
    }
    bool keys(const json& obj, const std::string& where, std::initializer_list<const char*> allowed) {
        if (!obj.is_object()) return fail((where.empty() ? "a " + std::string(kind) + " file" : "'" + where + "'") + " must be an object");
        std::set<std::string> ok(allowed.begin(), allowed.end());
        for (auto it = obj.begin(); it != obj.end(); ++it)
            if (!ok.count(it.key())) return fail("unknown key '" + where + (where.empty() ? "" : ".") + it.key() + "'");
        return true;
    }
    bool number(const json& obj, const char* key, double& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        const json& v = obj[key];
        if (!v.is_number()) return fail("'" + where + key + "' must be a number");
        out = v.get<double>();
        if (!std::isfinite(out)) return fail("'" + where + key + "' is not finite");
        return true;
    }
    // The same within [lo, hi]: shading inputs beyond the float range (a
    // light of 1e39) would reach the image as Inf and NaN.
    bool number(const json& obj, const char* key, double& out, const std::string& where, double lo, double hi) {
        if (!number(obj, key, out, where)) return false;
        if (obj.contains(key) && (out < lo || out > hi))
            return fail("'" + where + key + "' is " + formatNumber(out) + ", outside [" + formatNumber(lo) + ", " +
                        formatNumber(hi) + "]");
        return true;
    }
    // An integer within [lo, hi] (read as 64 bits: 4294967297 is not 1).
    bool integer(const json& obj, const char* key, int& out, const std::string& where, int lo, int hi) {
        if (!obj.contains(key)) return true;
        const json& v = obj[key];
        if (!v.is_number_integer()) return fail("'" + where + key + "' must be an integer");
        const int64_t x = v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX) ? INT64_MAX : v.get<int64_t>();
        if (x < lo || x > hi)
            return fail("'" + where + key + "' is " + std::to_string(x) + ", outside [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
        out = static_cast<int>(x);
        return true;
    }
    bool boolean(const json& obj, const char* key, bool& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        if (!obj[key].is_boolean()) return fail("'" + where + key + "' must be true or false");
        out = obj[key].get<bool>();
        return true;
    }
    bool string(const json& obj, const char* key, std::string& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        if (!obj[key].is_string()) return fail("'" + where + key + "' must be a string");
        out = obj[key].get<std::string>();
        return true;
    }
    bool pathOf(const json& obj, const char* key, std::string& out, const std::string& where) {
        std::string s;
        if (!string(obj, key, s, where)) return false;
        if (obj.contains(key)) out = s.empty() ? "" : (std::filesystem::path(s).is_absolute() ? s : (dir / s).lexically_normal().string());
        return true;
    }
    template <int N>
    bool vec(const json& obj, const char* key, glm::vec<N, double>& out, const std::string& where, double lo, double hi) {
        if (!vec<N>(obj, key, out, where)) return false;
        for (int i = 0; obj.contains(key) && i < N; ++i)
            if (out[i] < lo || out[i] > hi)
                return fail("'" + where + key + "' has " + formatNumber(out[i]) + ", outside [" + formatNumber(lo) +
                            ", " + formatNumber(hi) + "]");
        return true;
    }
    template <int N>
    bool vec(const json& obj, const char* key, glm::vec<N, double>& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        const json& v = obj[key];
        if (!v.is_array() || v.size() != N) return fail("'" + where + key + "' must be an array of " + std::to_string(N) + " numbers");
        for (int i = 0; i < N; ++i) {
            if (!v[i].is_number()) return fail("'" + where + key + "' must be an array of numbers");
            out[i] = v[i].get<double>();
            if (!std::isfinite(out[i])) return fail("'" + where + key + "' is not finite");
        }
        return true;
    }
};


}  // namespace subdisp
