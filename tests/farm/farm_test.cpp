// Captures on a real one-node Slurm cluster (tests/farm/slurm-up.sh, started by ctest as a fixture) through
// scripts/slurm_capture.sh, submitted from the repository root as a user would: an array job writes every frame
// once and the same bytes as one `flarelab capture` process (the fixture's reference); a job that follows it
// makes the contact sheet and an MP4; a task cancelled half-way and submitted again finishes its range with
// nothing half-written or left over; a bad script fails every task with its file:line and writes nothing; a
// task given a GPU where Vulkan sees none fails with that message instead of rendering on the CPU.
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

namespace fl::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 12;
// Relative on purpose: the job finds it (and the program) from SLURM_SUBMIT_DIR, not from its working folder.
const std::string kScript = "tests/farm/farm_demo.json";
const std::string kSlurmScript = "scripts/slurm_capture.sh";

std::string clusterDir() { return fs::weakly_canonical(FLARELAB_FARM_DIR "/cluster").string(); }
std::string referenceDir() { return FLARELAB_FARM_DIR "/reference"; }

// The environment of every Slurm command: this cluster, validation on in the jobs (sbatch exports the
// environment), the tag slurm-down.sh finds job processes by, and the program when it is not build/bin.
std::vector<std::string> slurmEnv() {
    std::vector<std::string> env = {"SLURM_CONF=" + clusterDir() + "/slurm.conf", "FLARELAB_VALIDATE=1",
                                    "FLARELAB_FARM_DIR=" + clusterDir()};
    std::error_code ec;
    if (!fs::equivalent(FLARELAB_EXE, repoPath("build/bin/flarelab"), ec))
        env.push_back(std::string("FLARELAB=") + FLARELAB_EXE);
    return env;
}

CliResult slurm(const std::vector<std::string>& argv) { return runProcess(argv, slurmEnv()); }

// scripts/setup.sh installs Slurm: a machine without it fails these tests (a skipped test would pass unseen),
// and so does a cluster that did not come up.
#define REQUIRE_CLUSTER()                                                                                    \
    do {                                                                                                     \
        ASSERT_NE(runProcess({"sbatch", "--version"}).exitCode, 127)                                         \
            << "Slurm is not installed (sbatch not found); scripts/setup.sh installs slurm-wlm";             \
        ASSERT_TRUE(fs::exists(clusterDir() + "/slurm.conf")) << "the farm fixture (slurm-up.sh) did not run";  \
        ASSERT_TRUE(fs::exists(referenceDir() + "/demo_0011.png")) << "the farm reference capture did not run"; \
    } while (0)

// sbatch --parsable ARGS scripts/slurm_capture.sh SCRIPT_ARGS: the job id.
std::string submit(const std::vector<std::string>& sbatchArgs, const std::vector<std::string>& scriptArgs) {
    std::vector<std::string> argv = {"sbatch", "--parsable", "--cpus-per-task=1"};
    argv.insert(argv.end(), sbatchArgs.begin(), sbatchArgs.end());
    argv.push_back(kSlurmScript);
    argv.insert(argv.end(), scriptArgs.begin(), scriptArgs.end());
    CliResult r = slurm(argv);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    std::string id = r.output.substr(0, r.output.find_first_of(";\n"));
    EXPECT_FALSE(id.empty()) << r.output;
    return id;
}

struct Task {
    std::string jobId, arrayTaskId, state, reason, exitCode;
};

// Every record of a job (one per array task, pending tasks folded into one) from `scontrol -o show job`.
std::vector<Task> tasksOf(const std::string& jobId, bool* answered = nullptr) {
    CliResult r = slurm({"scontrol", "-o", "show", "job", jobId});
    if (answered)
        *answered = r.exitCode == 0;
    std::vector<Task> tasks;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);) {
        std::map<std::string, std::string> fields;
        std::istringstream words(line);
        for (std::string word; words >> word;) {
            size_t eq = word.find('=');
            if (eq != std::string::npos)
                fields.emplace(word.substr(0, eq), word.substr(eq + 1));
        }
        if (fields.count("JobState"))
            tasks.push_back({fields["JobId"], fields["ArrayTaskId"], fields["JobState"], fields["Reason"],
                             fields["ExitCode"]});
    }
    return tasks;
}

bool finished(const std::string& state) {
    for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "BOOT_FAIL"})
        if (state == s)
            return true;
    return false;
}

// Polls (a fifth of a second; sbatch --wait backs off to many seconds) until every task has finished.
std::vector<Task> waitFor(const std::string& jobId, int timeoutS = 300) {
    const auto deadline = Clock::now() + std::chrono::seconds(timeoutS);
    std::vector<Task> tasks;
    int unanswered = 0;
    while (Clock::now() < deadline) {
        bool answered = false;
        tasks = tasksOf(jobId, &answered);
        if (!tasks.empty() && std::all_of(tasks.begin(), tasks.end(), [](const Task& t) { return finished(t.state); }))
            return tasks;
        // The cluster stopped under the test (the suite was killed): do not poll it for minutes.
        if (!answered && ++unanswered == 25) {
            ADD_FAILURE() << "scontrol does not answer about job " << jobId;
            return tasks;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    ADD_FAILURE() << "job " << jobId << " not finished after " << timeoutS << " s";
    slurm({"scancel", jobId});
    return tasks;
}

std::string readText(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::vector<uint8_t> bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), {});
}

std::vector<std::string> listing(const std::string& dir) {
    std::vector<std::string> names;
    if (fs::is_directory(dir))
        for (const fs::directory_entry& e : fs::directory_iterator(dir))
            names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string frameName(int i, const char* ext) {
    char name[64];
    std::snprintf(name, sizeof(name), "demo_%04d.%s", i, ext);
    return name;
}

// "captured N frame(s) of frames A-B" of one task's log.
struct Captured {
    int rendered = -1, first = -1, last = -1;
};
Captured capturedIn(const std::string& log) {
    std::smatch m;
    Captured c;
    if (std::regex_search(log, m, std::regex(R"(captured (\d+) frame\(s\) of frames (\d+)-(\d+))")))
        c = {std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3])};
    return c;
}

// Every file of the single-process reference is there with the same bytes, and nothing else but `extra`.
void expectSameAsReference(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> expected = listing(referenceDir());
    expected.insert(expected.end(), extra.begin(), extra.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(listing(out), expected);
    for (const std::string& name : listing(referenceDir()))
        EXPECT_TRUE(bytes(out + "/" + name) == bytes(referenceDir() + "/" + name)) << name << " differs";
}

double meanAbsDiff(const PngImage& a, const PngImage& b) {
    if (a.width != b.width || a.height != b.height)
        return 1e9;
    double sum = 0.0;
    size_t n = 0;
    for (size_t k = 0; k < a.rgba8.size(); ++k)
        if (k % 4 != 3) {
            sum += std::abs(int(a.rgba8[k]) - int(b.rgba8[k]));
            ++n;
        }
    return sum / double(n);
}

TEST(Farm, ArrayOfFourMatchesOneProcessAndIsAssembled) {
    REQUIRE_CLUSTER();
    const std::string dir = makeTempDir("farm-array"), out = dir + "/out", logs = dir + "/logs";
    fs::create_directories(logs);
    // --chdir elsewhere: the job must not depend on its working folder.
    const std::string job = submit({"--array=0-3", "--output=" + logs + "/%A_%a.out", "--chdir=" + logs},
                                   {kScript, out});
    const std::string assemble = submit({"--dependency=afterok:" + job, "--output=" + logs + "/assemble.out",
                                         "--chdir=" + logs}, {"--assemble", kScript, out});
    std::vector<Task> tasks = waitFor(job);
    std::vector<Task> assembled = waitFor(assemble);
    ASSERT_EQ(tasks.size(), 4u);
    for (const Task& t : tasks) {
        EXPECT_EQ(t.state, "COMPLETED") << "task " << t.arrayTaskId;
        EXPECT_EQ(t.exitCode, "0:0") << "task " << t.arrayTaskId;
    }

    // Each frame rendered by exactly one task, on lavapipe (the node has no GPU and none was asked for).
    std::vector<int> renderedBy(kFrames, 0);
    int rendered = 0;
    for (int task = 0; task < 4; ++task) {
        const std::string log = readText(logs + "/" + job + "_" + std::to_string(task) + ".out");
        EXPECT_NE(log.find("slurm_capture: device "), std::string::npos) << log;
        EXPECT_NE(log.find("[cpu]"), std::string::npos) << log;
        EXPECT_NE(log.find("device: llvmpipe"), std::string::npos) << log;
        EXPECT_EQ(log.find("already there"), std::string::npos) << log;
        Captured c = capturedIn(log);
        ASSERT_GE(c.rendered, 0) << log;
        EXPECT_EQ(c.rendered, c.last - c.first + 1) << log;
        rendered += c.rendered;
        for (int f = std::max(c.first, 0); f <= std::min(c.last, kFrames - 1); ++f)
            ++renderedBy[size_t(f)];
    }
    EXPECT_EQ(rendered, kFrames);
    for (int f = 0; f < kFrames; ++f)
        EXPECT_EQ(renderedBy[size_t(f)], 1) << "frame " << f;

    // The assembly: nothing left to render, the contact sheet and a 12-frame H.264 movie at the script's rate.
    ASSERT_EQ(assembled.size(), 1u);
    const std::string assembleLog = readText(logs + "/assemble.out");
    EXPECT_EQ(assembled[0].state, "COMPLETED") << assembleLog;
    EXPECT_NE(assembleLog.find("captured 0 frame(s)"), std::string::npos) << assembleLog;
    EXPECT_NE(assembleLog.find("12 already there"), std::string::npos) << assembleLog;
    expectSameAsReference(out, {"farm_demo.mp4"});

    const std::string movie = out + "/farm_demo.mp4";
    CliResult probe = runProcess({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                  "-show_entries", "stream=codec_name,width,height,nb_read_frames,avg_frame_rate",
                                  "-of", "default=noprint_wrappers=1", movie});
    ASSERT_EQ(probe.exitCode, 0) << probe.output;
    for (const char* field : {"codec_name=h264", "width=160", "height=90", "nb_read_frames=12", "avg_frame_rate=6/1"})
        EXPECT_NE(probe.output.find(field), std::string::npos) << field << " in\n" << probe.output;
    // Its first picture is frame 0 (H.264 is lossy: close to it, and closer than to the last frame).
    CliResult first = runProcess({"ffmpeg", "-nostdin", "-v", "error", "-i", movie, "-frames:v", "1",
                                  dir + "/movie_0000.png"});
    ASSERT_EQ(first.exitCode, 0) << first.output;
    PngImage decoded = readPng(dir + "/movie_0000.png");
    double toFirst = meanAbsDiff(decoded, readPng(out + "/demo_0000.png"));
    double toLast = meanAbsDiff(decoded, readPng(out + "/demo_0011.png"));
    EXPECT_LT(toFirst, 6.0);
    EXPECT_LT(toFirst, toLast);
}

// Submits a 2-task array and cancels task 1 (frames 6-11) once its first frame is complete on disk. Returns
// how many of its frames were complete when it stopped: 6 when it finished before the cancel reached it.
int cancelTaskOneAfterItsFirstFrame(const std::string& out, const std::string& logs) {
    const std::string job = submit({"--array=0-1", "--output=" + logs + "/%A_%a.out", "--chdir=" + logs},
                                   {kScript, out});
    const auto deadline = Clock::now() + std::chrono::seconds(300);
    while (!fs::exists(out + "/" + frameName(6, "exr")) && Clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(fs::exists(out + "/" + frameName(6, "exr"))) << readText(logs + "/" + job + "_1.out");
    CliResult cancel = slurm({"scancel", job + "_1"});
    EXPECT_EQ(cancel.exitCode, 0) << cancel.output;
    std::vector<Task> tasks = waitFor(job);
    EXPECT_EQ(tasks.size(), 2u);
    int done = 0;
    for (int f = 6; f < kFrames; ++f) {
        const bool png = fs::exists(out + "/" + frameName(f, "png")), exr = fs::exists(out + "/" + frameName(f, "exr"));
        // Whatever is there under a final name is complete: it decodes.
        if (png) {
            EXPECT_NO_THROW(readPng(out + "/" + frameName(f, "png"))) << f;
        }
        if (exr) {
            EXPECT_NO_THROW(readExr(out + "/" + frameName(f, "exr"))) << f;
        }
        done += png && exr;
    }
    for (const Task& t : tasks)
        if (t.arrayTaskId == "0" || done < 6) {
            EXPECT_EQ(t.state, t.arrayTaskId == "1" ? "CANCELLED" : "COMPLETED") << "task " << t.arrayTaskId;
        }
    return done;
}

TEST(Farm, CancelledTaskSubmittedAgainFinishesItsRange) {
    REQUIRE_CLUSTER();
    const std::string dir = makeTempDir("farm-cancel"), logs = dir + "/logs";
    fs::create_directories(logs);
    // The cancel races the task's remaining five frames (about a second of one CPU): on the rare run where
    // the task wins, try again in a fresh folder.
    std::string out;
    int done = 6;
    for (int attempt = 0; attempt < 3 && done == 6 && !HasFailure(); ++attempt) {
        out = dir + "/out" + std::to_string(attempt);
        done = cancelTaskOneAfterItsFirstFrame(out, logs);
    }
    ASSERT_FALSE(HasFailure());
    ASSERT_GE(done, 1);
    ASSERT_LT(done, 6) << "task 1 finished before the cancel reached it, three times";

    // Task 1 of 2 again: it renders only what it had not finished, and cleans up what the cancel cut short.
    const std::string again = submit({"--array=1", "--output=" + logs + "/%A_%a.out", "--chdir=" + logs},
                                     {"--tasks", "2", kScript, out});
    std::vector<Task> redo = waitFor(again);
    ASSERT_EQ(redo.size(), 1u);
    const std::string log = readText(logs + "/" + again + "_1.out");
    EXPECT_EQ(redo[0].state, "COMPLETED") << log;
    EXPECT_EQ(redo[0].exitCode, "0:0") << log;
    Captured c = capturedIn(log);
    EXPECT_EQ(c.first, 6) << log;
    EXPECT_EQ(c.last, 11) << log;
    EXPECT_EQ(c.rendered, 6 - done) << log;
    EXPECT_NE(log.find(std::to_string(done) + " already there"), std::string::npos) << log;
    expectSameAsReference(out);
}

TEST(Farm, BadScriptFailsEveryTaskWithItsLine) {
    REQUIRE_CLUSTER();
    const std::string dir = makeTempDir("farm-bad"), out = dir + "/out", logs = dir + "/logs";
    fs::create_directories(logs);
    std::ofstream(dir + "/bad.json") << "{\n  \"scene\": \"" << repoPath("scenes/outdoor.gltf")
                                     << "\",\n  \"frames\": 4,\n  \"shots\": [{\"from\": 0, \"to\": 3, \"view\": \"x\"}]\n}";
    const std::string job = submit({"--array=0-1", "--output=" + logs + "/%A_%a.out", "--chdir=" + logs},
                                   {dir + "/bad.json", out});
    const std::string assemble = submit({"--dependency=afterok:" + job, "--output=" + logs + "/assemble.out"},
                                        {"--assemble", dir + "/bad.json", out});
    std::vector<Task> tasks = waitFor(job);
    ASSERT_EQ(tasks.size(), 2u);
    for (const Task& t : tasks) {
        const std::string log = readText(logs + "/" + job + "_" + t.arrayTaskId + ".out");
        EXPECT_EQ(t.state, "FAILED") << log;
        EXPECT_EQ(t.exitCode, "1:0") << log;
        EXPECT_NE(log.find("bad.json:4:"), std::string::npos) << log;
    }
    EXPECT_TRUE(listing(out).empty()) << "frames were written";
    // The job after the array never starts.
    std::vector<Task> waiting;
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    do {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        waiting = tasksOf(assemble);
    } while (Clock::now() < deadline && !waiting.empty() && waiting[0].reason != "DependencyNeverSatisfied");
    ASSERT_EQ(waiting.size(), 1u);
    EXPECT_EQ(waiting[0].state, "PENDING");
    EXPECT_EQ(waiting[0].reason, "DependencyNeverSatisfied");
    slurm({"scancel", assemble});
    EXPECT_FALSE(fs::exists(logs + "/assemble.out"));
}

// The cluster's one "GPU" is /dev/null (slurm-up.sh): Slurm hands it out as it would a real one.
TEST(Farm, TaskGivenAGpuThatVulkanDoesNotSeeFailsClearly) {
    REQUIRE_CLUSTER();
    const std::string dir = makeTempDir("farm-gpu"), out = dir + "/out", logs = dir + "/logs";
    fs::create_directories(logs);
    const std::string job = submit({"--gres=gpu:1", "--array=0", "--output=" + logs + "/%A_%a.out"}, {kScript, out});
    std::vector<Task> tasks = waitFor(job);
    ASSERT_EQ(tasks.size(), 1u);
    const std::string log = readText(logs + "/" + job + "_0.out");
    EXPECT_EQ(tasks[0].state, "FAILED") << log;
    EXPECT_EQ(tasks[0].exitCode, "1:0") << log;
    EXPECT_NE(log.find("Slurm gave this job a GPU (0) but Vulkan sees no GPU here"), std::string::npos) << log;
    EXPECT_EQ(log.find("device: llvmpipe"), std::string::npos) << "rendered on the CPU:\n" << log;
    EXPECT_TRUE(listing(out).empty()) << "frames were written";
}

} // namespace
} // namespace fl::test
