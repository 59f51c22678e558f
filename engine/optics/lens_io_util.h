#pragma once
// Shared helpers of the lens parsers: numbers and errors with file:line.
#include "core/error.h"
#include "core/input_limits.h"
#include "core/text_file.h"

#include <string>

namespace fl::optics::detail {

struct LineContext {
    const TextFile& file;
    int line = 0; // 1-based

    [[noreturn]] void fail(const std::string& what) const { throwUserError(file.path, line, what); }

    double number(const std::string& token, const char* what) const {
        double v = 0.0;
        if (!parseDouble(token, v)) {
            std::string hint = token.find(',') != std::string::npos ? " (decimal commas are not accepted)" : "";
            fail(std::string("malformed number '") + token + "' for " + what + hint);
        }
        return v;
    }
    long integer(const std::string& token, const char* what) const {
        long v = 0;
        if (!parseInt(token, v)) fail(std::string("malformed integer '") + token + "' for " + what);
        return v;
    }
};

} // namespace fl::optics::detail
