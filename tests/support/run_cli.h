#pragma once
// Runs build/bin/flarelab as a user would and captures its exit code and output.
#include <string>
#include <vector>

namespace fl::test {

struct CliResult {
    int exitCode = -1;   // the process's exit status; 128+N when killed by signal N
    std::string output;  // stdout and stderr together
};

// Arguments are passed without a shell. extraEnv: "NAME=value" entries added to the environment.
CliResult runFlarelab(const std::vector<std::string>& args, const std::vector<std::string>& extraEnv = {});
// Runs any program (looked up on PATH) the same way.
CliResult runProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extraEnv = {});
// A fresh empty folder under the test temp dir, unique per call.
std::string makeTempDir(const std::string& tag);
std::string repoPath(const std::string& relative);

} // namespace fl::test
