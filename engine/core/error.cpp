#include "core/error.h"

namespace fl {

std::string formatLocation(const std::string& file, int line, const std::string& what) {
    if (file.empty())
        return what;
    if (line <= 0)
        return file + ": " + what;
    return file + ":" + std::to_string(line) + ": " + what;
}

void throwUserError(const std::string& file, int line, const std::string& what) {
    throw UserError(formatLocation(file, line, what));
}

void throwUserError(const std::string& what) { throw UserError(what); }

} // namespace fl
