#pragma once
// The three kinds of error (see STYLE.md): a Vulkan call that must not fail (VK_CHECK in gpu/vk_check.h),
// an expected runtime status (handled where it happens), and a mistake in a user's file or command line,
// which is a UserError carrying "file:line: what is wrong" and leads to a non-zero exit.

#include <stdexcept>
#include <string>

namespace fl {

// Exit codes of the flarelab program.
enum ExitCode : int {
    kExitOk = 0,
    kExitUserError = 1,         // bad input: file, field or command-line value
    kExitValidation = 3,        // the Vulkan validation layer reported something
    kExitRuntime = 4,           // a GPU or system failure
};

class UserError : public std::runtime_error {
public:
    explicit UserError(const std::string& message) : std::runtime_error(message) {}
};

// "file:line: what" (line 0 leaves the line out; an empty file leaves the location out).
std::string formatLocation(const std::string& file, int line, const std::string& what);
[[noreturn]] void throwUserError(const std::string& file, int line, const std::string& what);
[[noreturn]] void throwUserError(const std::string& what);

} // namespace fl
