// Whether a path can be read as an input file: it exists and is a regular
// file (a directory would fail deep inside a parser, a FIFO or a device
// would block or never end). The message is the one line a user reads.
#pragma once

#include <filesystem>
#include <string>

#include "core/result.h"

namespace subdisp {

inline Status checkInputFile(const std::string& path) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (ec || st.type() == std::filesystem::file_type::not_found) return makeError(path, "no such file");
    if (st.type() == std::filesystem::file_type::directory) return makeError(path, "is a directory, not a file");
    if (st.type() != std::filesystem::file_type::regular) return makeError(path, "is not a regular file");
    return okStatus();
}

}  // namespace subdisp
