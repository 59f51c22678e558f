#include "support/run_cli.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fl::test {

CliResult runFlarelab(const std::vector<std::string>& args, const std::vector<std::string>& extraEnv) {
    std::vector<std::string> argv = {FLARELAB_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    return runProcess(argv, extraEnv);
}

CliResult runProcess(const std::vector<std::string>& argvIn, const std::vector<std::string>& extraEnv) {
    int pipeFds[2];
    CliResult result;
    if (pipe(pipeFds) != 0)
        return result;
    pid_t pid = fork();
    if (pid == 0) {
        dup2(pipeFds[1], 1);
        dup2(pipeFds[1], 2);
        close(pipeFds[0]);
        close(pipeFds[1]);
        for (const std::string& e : extraEnv)
            putenv(strdup(e.c_str()));
        std::vector<char*> argv;
        std::vector<std::string> copy = argvIn;
        for (std::string& a : copy)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        execvp(copy[0].c_str(), argv.data());
        _exit(127);
    }
    close(pipeFds[1]);
    char buffer[4096];
    ssize_t n;
    while ((n = read(pipeFds[0], buffer, sizeof(buffer))) > 0)
        result.output.append(buffer, size_t(n));
    close(pipeFds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
}

std::string makeTempDir(const std::string& tag) {
    static int counter = 0;
    std::filesystem::path base = std::filesystem::temp_directory_path() /
                                 ("flarelab-test-" + std::to_string(getpid()) + "-" + tag + "-" +
                                  std::to_string(counter++));
    std::filesystem::remove_all(base);
    std::filesystem::create_directories(base);
    return base.string();
}

std::string repoPath(const std::string& relative) { return std::string(FLARELAB_REPO_DIR) + "/" + relative; }

} // namespace fl::test
