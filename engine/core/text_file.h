#pragma once
// Reading user text files: the whole file as UTF-8 lines, whatever its encoding on disk (UTF-8 with or
// without BOM, UTF-16 LE/BE with BOM), line endings LF, CRLF or CR. Line numbers are 1-based.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fl {

struct TextFile {
    std::string path;               // as the user named it, for messages
    std::vector<std::string> lines; // without line terminators
};

// Throws UserError "path: cannot open" or "path: not a text file" (NUL bytes without a UTF-16 BOM).
TextFile readTextFile(const std::filesystem::path& path);
std::vector<unsigned char> readBinaryFile(const std::filesystem::path& path);

// Appends the code point as UTF-8 (1 to 4 bytes).
void appendUtf8(std::string& out, uint32_t codePoint);
// Trim ASCII whitespace at both ends.
std::string trim(const std::string& s);
// Split on runs of whitespace.
std::vector<std::string> splitWhitespace(const std::string& s);
// Strict number parse: the whole token must be a finite number ("1,5" and "1.5x" fail).
bool parseDouble(const std::string& token, double& value);
bool parseInt(const std::string& token, long& value);

} // namespace fl
