#pragma once
// CLI11 validators shared by every command. CLI::Range alone lets "nan" through (NaN compares false).

#include "core/text_file.h"

#include <CLI/CLI.hpp>

namespace fl::app {

inline CLI::Validator finiteNumber() {
    return CLI::Validator(
        [](std::string& value) -> std::string {
            double parsed = 0.0;
            if (!parseDouble(value, parsed))
                return "not a finite number: " + value;
            return {};
        },
        "FINITE");
}

} // namespace fl::app
