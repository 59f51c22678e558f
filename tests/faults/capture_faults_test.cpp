// Faults a capture meets on a farm or a user's disk: killed (SIGKILL) at random points many times in a row and
// resumed each time; a full disk; an output folder that cannot be listed or written. In every case every file
// under a final name is complete, and the run that fails says why and exits non-zero.
#include "capture/image_io.h"
#include "core/error.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <linux/capability.h>
#include <sys/mount.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fl::test {
namespace {

namespace fs = std::filesystem;

// 320 x 180, the flare on (the demo's lens), the EXR with three layers: each frame draws the view three times.
std::string writeScript(const std::string& dir, int frames) {
    const std::string path = dir + "/shot.json";
    std::ofstream(path) << R"({
  "scene": ")" << repoPath("scenes/outdoor.gltf") << R"(",
  "lens": ")" << repoPath("lenses/dgauss-50mm.lens") << R"(",
  "width": 320, "height": 180, "frames": )" << frames << R"(, "fps": 6,
  "output": {"name": "f_%04d", "layers": ["beauty", "scene", "flare"]},
  "sun": {"keys": [{"time": 0, "azimuth_deg": -8, "elevation_deg": 4}, {"time": 1, "azimuth_deg": 8, "elevation_deg": 5}]},
  "shots": [{"from": 0, "to": )" << frames - 1 << R"(, "overlay": true}]
})";
    return path;
}

std::vector<char> bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>((std::istreambuf_iterator<char>(in)), {});
}

std::vector<std::string> listing(const std::string& dir) {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

bool endsWith(const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// Every file under a final name (not a ".NAME.tmpPID.ext" temporary) decodes, and is the uninterrupted
// run's file byte for byte. Returns how many there are.
int checkFinalFiles(const std::string& dir, const std::string& reference) {
    int count = 0;
    for (const std::string& name : listing(dir)) {
        if (name[0] == '.') continue;
        ++count;
        if (endsWith(name, ".png")) EXPECT_NO_THROW(readPng(dir + "/" + name)) << name;
        if (endsWith(name, ".exr")) EXPECT_NO_THROW(readExr(dir + "/" + name)) << name;
        EXPECT_EQ(bytes(dir + "/" + name), bytes(reference + "/" + name)) << name << " differs from the full run's";
    }
    return count;
}

// A capture started as its own process, with what the fault needs set in the child before exec.
struct Child {
    pid_t pid = -1;
    std::string log;
};
struct ChildSetup {
    rlim_t fileSizeLimit = RLIM_INFINITY; // RLIMIT_FSIZE: writes past it fail with EFBIG
    // Root keeps its uid but loses the capabilities that override file permissions (CAP_DAC_OVERRIDE,
    // CAP_DAC_READ_SEARCH, from the bounding set, so exec does not give them back), so that permissions apply
    // to it too. (Not nobody: a clone in a private folder, as mktemp -d makes, is out of nobody's reach.)
    bool dropRoot = false;
};

Child startCapture(const std::vector<std::string>& args, const std::string& log, const ChildSetup& setup = {}) {
    Child c;
    c.log = log;
    c.pid = fork();
    if (c.pid == 0) {
        const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(out, 1);
        dup2(out, 2);
        if (setup.fileSizeLimit != RLIM_INFINITY) {
            signal(SIGXFSZ, SIG_IGN); // kept across exec: the write fails with EFBIG instead of killing
            rlimit limit{setup.fileSizeLimit, setup.fileSizeLimit};
            setrlimit(RLIMIT_FSIZE, &limit);
        }
        if (setup.dropRoot && (prctl(PR_CAPBSET_DROP, CAP_DAC_OVERRIDE, 0, 0, 0) != 0 ||
                               prctl(PR_CAPBSET_DROP, CAP_DAC_READ_SEARCH, 0, 0, 0) != 0)) {
            std::fprintf(stderr, "cannot drop the file-permission capabilities: %s\n", std::strerror(errno));
            _exit(126);
        }
        std::vector<char*> argv = {const_cast<char*>(FLARELAB_EXE)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(FLARELAB_EXE, argv.data());
        _exit(127);
    }
    return c;
}

int wait(const Child& c) {
    int status = 0;
    waitpid(c.pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string readLog(const Child& c) {
    std::ifstream in(c.log);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Twenty SIGKILLs in a row at random points of the run (startup, drawing, writing), each followed by a
// --resume that is itself killed; a last --resume completes. After each kill every final file is complete
// and equal to the uninterrupted run's; at the end every frame is there once and the folders are equal.
TEST(CaptureFaults, TwentyKillsInARowResumeToTheSameFiles) {
    const std::string dir = makeTempDir("capkill20");
    const int frames = 6;
    const std::string script = writeScript(dir, frames);
    const auto t0 = std::chrono::steady_clock::now();
    CliResult full = runFlarelab({"capture", script, "--out", dir + "/full"});
    ASSERT_EQ(full.exitCode, 0) << full.output;
    const double runS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Kill points uniform over the start-up and about two frames: each run gets a little further on average,
    // and the kills land in every phase (start-up, drawing, writing) rather than mostly after the end.
    const double spanS = runS * 2.5 / frames + 0.5;
    std::mt19937 random(20261218); // fixed: a failure reproduces
    std::uniform_real_distribution<double> killAtS(0.0, spanS);
    // Runs until 20 were killed: a run that ends before its kill point (once every frame is there, a resume
    // has little to do) does not count.
    int killed = 0, finished = 0;
    for (int k = 0; killed < 20 && k < 80; ++k) {
        std::vector<std::string> args = {"capture", script, "--out", dir + "/cut"};
        if (k > 0) args.push_back("--resume");
        Child c = startCapture(args, dir + "/log.txt");
        std::this_thread::sleep_for(std::chrono::duration<double>(killAtS(random)));
        kill(c.pid, SIGKILL);
        const int status = wait(c);
        if (status == 128 + SIGKILL) ++killed;
        else if (status == 0) ++finished;
        else ADD_FAILURE() << "run " << k << " exited " << status << ": " << readLog(c);
        checkFinalFiles(dir + "/cut", dir + "/full");
    }
    std::printf("%d runs: %d killed, %d finished before their kill (kill points 0..%.2f s, full run %.2f s)\n",
                killed + finished, killed, finished, spanS, runS);
    EXPECT_EQ(killed, 20) << "the kill points missed the runs";
    CliResult last = runFlarelab({"capture", script, "--out", dir + "/cut", "--resume"});
    ASSERT_EQ(last.exitCode, 0) << last.output;
    EXPECT_EQ(listing(dir + "/cut"), listing(dir + "/full")); // no leftover, nothing twice
    EXPECT_EQ(checkFinalFiles(dir + "/cut", dir + "/full"), 2 * frames + 1); // PNG + EXR per frame, the sheet
}

// A write that fails (ENOSPC, EFBIG, EACCES) ends the run with the file's name and the system's reason,
// exit 1, and no file under a final name that is not complete, no temporary left.
void expectCleanWriteFailure(const std::string& out, const Child& c, const std::string& reason) {
    const int status = wait(c);
    const std::string log = readLog(c);
    EXPECT_EQ(status, kExitUserError) << log;
    EXPECT_NE(log.find(": cannot write (" + reason + ")"), std::string::npos) << log;
    for (const std::string& name : listing(out)) {
        EXPECT_NE(name[0], '.') << "temporary left: " << name;
        if (endsWith(name, ".png")) EXPECT_NO_THROW(readPng(out + "/" + name)) << name;
        if (endsWith(name, ".exr")) EXPECT_NO_THROW(readExr(out + "/" + name)) << name;
    }
}

// A full disk: a 256 KiB tmpfs where the run has the privilege to mount one (root), and in any case a file size
// limit (RLIMIT_FSIZE) of 64 KiB, under which write(2) fails with EFBIG as it does with ENOSPC on a full disk.
TEST(CaptureFaults, FullDiskGivesAClearErrorAndNoHalfWrittenFile) {
    const std::string dir = makeTempDir("capfull");
    const std::string script = writeScript(dir, 2);
    fs::create_directories(dir + "/limited");
    Child limited = startCapture({"capture", script, "--out", dir + "/limited"}, dir + "/limited.log",
                                 ChildSetup{64 * 1024, false});
    expectCleanWriteFailure(dir + "/limited", limited, "File too large");

    fs::create_directories(dir + "/tmpfs");
    if (mount("tmpfs", (dir + "/tmpfs").c_str(), "tmpfs", 0, "size=256k") != 0) {
        std::printf("tmpfs not mounted (%s): the full tmpfs case is not run\n", std::strerror(errno));
        return;
    }
    Child full = startCapture({"capture", script, "--out", dir + "/tmpfs"}, dir + "/tmpfs.log");
    expectCleanWriteFailure(dir + "/tmpfs", full, "No space left on device");
    umount2((dir + "/tmpfs").c_str(), MNT_DETACH);
}

// A folder without read permission (cannot be listed) and one without write permission. Root reads and
// writes any folder, so the run then loses the capabilities that let it.
TEST(CaptureFaults, UnreadableOrUnwritableOutputFolder) {
    const std::string dir = makeTempDir("capperm");
    const std::string script = writeScript(dir, 1);
    const bool root = geteuid() == 0;
    fs::create_directories(dir + "/unreadable");
    fs::permissions(dir + "/unreadable", fs::perms::owner_write | fs::perms::owner_exec | fs::perms::others_write |
                                             fs::perms::others_exec);
    Child a = startCapture({"capture", script, "--out", dir + "/unreadable"}, dir + "/unreadable.log",
                           ChildSetup{RLIM_INFINITY, root});
    EXPECT_EQ(wait(a), kExitUserError) << readLog(a);
    EXPECT_NE(readLog(a).find(dir + "/unreadable: --out: cannot read this folder (Permission denied)"),
              std::string::npos) << readLog(a);
    fs::permissions(dir + "/unreadable", fs::perms::all);
    EXPECT_TRUE(fs::is_empty(dir + "/unreadable"));

    fs::create_directories(dir + "/unwritable");
    fs::permissions(dir + "/unwritable", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_read |
                                             fs::perms::others_exec);
    Child b = startCapture({"capture", script, "--out", dir + "/unwritable"}, dir + "/unwritable.log",
                           ChildSetup{RLIM_INFINITY, root});
    expectCleanWriteFailure(dir + "/unwritable", b, "Permission denied");
    EXPECT_TRUE(fs::is_empty(dir + "/unwritable"));
    fs::permissions(dir + "/unwritable", fs::perms::all);
}

} // namespace
} // namespace fl::test
