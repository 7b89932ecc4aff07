// File paths as the readers and writers see them: whether a path can be
// read as an input file, and the extension that chooses a file's format.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include "core/result.h"

namespace subdisp {

// Whether a path can be read as an input file: it exists and is a regular
// file (a directory would fail deep inside a parser, a FIFO or a device
// would block or never end). The message is the one line a user reads.
inline Status checkInputFile(const std::string& path) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (ec || st.type() == std::filesystem::file_type::not_found) return makeError(path, "no such file");
    if (st.type() == std::filesystem::file_type::directory) return makeError(path, "is a directory, not a file");
    if (st.type() != std::filesystem::file_type::regular) return makeError(path, "is not a regular file");
    return okStatus();
}

// A path's extension in lower case (".PLY" -> ".ply", "x.Exr" -> ".exr"),
// as every reader and writer chooses a format by it.
inline std::string lowerExtension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

}  // namespace subdisp
