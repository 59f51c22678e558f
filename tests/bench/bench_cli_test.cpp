// `flarelab bench flare` on a tiny sweep, as a user runs it: every column of its CSV is filled (numbers
// finite), the charts are drawn, and a deliberately wrong ghost (the front element's index of refraction
// altered in the lens the methods render) shows a large error against the reference of the true lens.
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fl::test {
namespace {

std::vector<std::string> splitCsvLine(const std::string& line, std::vector<bool>& quoted) {
    std::vector<std::string> out;
    quoted.clear();
    std::string cur;
    bool inQuotes = false, wasQuoted = false;
    for (char c : line) {
        if (c == '"') inQuotes = !inQuotes, wasQuoted = true;
        else if (c == ',' && !inQuotes) out.push_back(cur), quoted.push_back(wasQuoted), cur.clear(), wasQuoted = false;
        else cur += c;
    }
    out.push_back(cur), quoted.push_back(wasQuoted);
    return out;
}

using Row = std::map<std::string, std::string>;

// Reads a CSV; fails the test when a row has a different number of fields than the header, an empty field
// or an unquoted field that is not a finite number.
std::vector<Row> readCsv(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << path;
    std::string line;
    std::vector<bool> quoted;
    std::getline(in, line);
    const std::vector<std::string> header = splitCsvLine(line, quoted);
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> f = splitCsvLine(line, quoted);
        EXPECT_EQ(f.size(), header.size()) << path << ": " << line;
        Row row;
        for (size_t i = 0; i < f.size() && i < header.size(); ++i) {
            EXPECT_FALSE(f[i].empty()) << path << ": empty " << header[i] << " in " << line;
            if (!quoted[i]) {
                char* end = nullptr;
                const double v = std::strtod(f[i].c_str(), &end);
                EXPECT_TRUE(end && *end == '\0' && std::isfinite(v)) << path << ": " << header[i] << " = " << f[i];
            }
            row[header[i]] = f[i];
        }
        rows.push_back(row);
    }
    return rows;
}

const Row* findRow(const std::vector<Row>& rows, const std::string& method, double sun) {
    for (const Row& r : rows)
        if (r.at("method") == method && std::abs(std::stod(r.at("sun_deg")) - sun) < 1e-9) return &r;
    return nullptr;
}

std::vector<std::string> tinyArgs(const std::string& out, const std::string& sun) {
    return {"bench", "flare", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--sun-deg", sun, "--out", out,
            "--quick", "--grids", "8,16", "--wavelengths", "1", "--culls", "1e-3", "--size", "128x72", "--flare-resolution", "1",
            "--frames", "2", "--warmup", "1", "--compare-width", "48", "--top", "2", "--ref-rays", "400000",
            "--ref-min-rays", "256", "--ref-pilot-rays", "256", "--ref-pilot-grid", "16", "--ref-wavelengths", "8"};
}

TEST(BenchFlare, TinySweepFillsEveryColumnAndAWrongGhostShows) {
    const std::string out = makeTempDir("bench-flare");
    const CliResult r = runFlarelab(tinyArgs(out, "5,15"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::vector<Row> rows = readCsv(out + "/results.csv");
    // baseline, fixed 8 and 16 at 1 wavelength, adaptive 1e-3, the three presets, paraxial 1e-3; two angles
    EXPECT_EQ(rows.size(), 16u);
    for (const std::string preset : {"preset-draft", "preset-default", "preset-quality"})
        EXPECT_NE(findRow(rows, preset, 15.0), nullptr) << preset;
    EXPECT_FALSE(readCsv(out + "/ghosts.csv").empty());
    EXPECT_EQ(readCsv(out + "/references.csv").size(), 2u);
    EXPECT_TRUE(std::filesystem::exists(out + "/results.json"));
    for (const std::string ext : {".png", ".svg"})
        EXPECT_TRUE(std::filesystem::exists(out + "/chart-dgauss.50mm-15deg" + ext)) << r.output;
    for (const Row& row : rows) {
        EXPECT_EQ(row.at("non_finite"), "0") << row.at("method");
        EXPECT_GT(std::stod(row.at("wall_frame_ms")), 0.0) << row.at("method");
    }
    const Row* good = findRow(rows, "adaptive-c1e-03", 15.0);
    ASSERT_NE(good, nullptr);
    const double goodL1 = std::stod(good->at("l1"));

    // The wrong lens: the first element's glass (n_d 1.67) made 1.85; the same surfaces, so the same ghosts.
    std::ifstream lensIn(repoPath("lenses/dgauss-50mm.lens"));
    std::stringstream text;
    text << lensIn.rdbuf();
    std::string lens = text.str();
    const size_t at = lens.find("medium 1.67");
    ASSERT_NE(at, std::string::npos);
    lens.replace(at, std::string("medium 1.67").size(), "medium 1.85");
    const std::string wrongLens = out + "/wrong.lens";
    std::ofstream(wrongLens) << lens;
    const std::string outWrong = out + "/wrong";
    std::vector<std::string> args = tinyArgs(outWrong, "15");
    args.insert(args.end(), {"--method-lens", wrongLens, "--no-plot"});
    const CliResult w = runFlarelab(args);
    ASSERT_EQ(w.exitCode, 0) << w.output;
    const std::vector<Row> wrongRows = readCsv(outWrong + "/results.csv");
    const Row* bad = findRow(wrongRows, "adaptive-c1e-03", 15.0);
    ASSERT_NE(bad, nullptr);
    const double badL1 = std::stod(bad->at("l1"));
    EXPECT_GT(badL1, 0.5) << "correct lens " << goodL1;
    EXPECT_GT(badL1, 3.0 * goodL1);
}

TEST(BenchFlare, BadArgumentsFailWithAClearMessage) {
    const std::string out = makeTempDir("bench-flare-bad");
    CliResult r = runFlarelab({"bench", "flare", "--lens", repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg", "95",
                               "--out", out, "--quick"});
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("--sun-deg"), std::string::npos) << r.output;
    r = runFlarelab({"bench", "flare", "--lens", repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg", "10", "--out",
                     out, "--size", "12x7"});
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
}

// `flarelab bench frame SCENE --lens FILE`: the whole frame with the flare and the overlay, its CSV filled.
TEST(BenchFrame, WithALensTimesTheFlareAndTheOverlay) {
    const std::string out = makeTempDir("bench-frame");
    const std::string csv = out + "/frame.csv";
    const CliResult r = runFlarelab({"bench", "frame", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--sun-deg",
                                     "5,0", "--sizes", "160x90", "96x54", "--frames", "2", "--warmup", "1", "--csv",
                                     csv, "--grid", "8"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::vector<Row> rows = readCsv(csv);
    std::map<std::string, int> passes;
    std::map<std::string, double> totalMs; // per size
    for (const Row& row : rows)
        if (row.at("pass") == "total") totalMs[row.at("width") + "x" + row.at("height")] = std::stod(row.at("gpu_ms_median"));
    for (const Row& row : rows) {
        EXPECT_NE(row.at("lens").find("dgauss-50mm.lens"), std::string::npos);
        // A pass that was not timed is written as 0 and a NaN as -1: every pass here does GPU work, so its
        // median is > 0, and no pass takes longer than the whole frame it is part of.
        const double ms = std::stod(row.at("gpu_ms_median"));
        EXPECT_GT(ms, 0.0) << row.at("pass");
        EXPECT_LE(ms, totalMs[row.at("width") + "x" + row.at("height")] * 1.0001) << row.at("pass");
        EXPECT_GT(std::stod(row.at("cpu_frame_ms_median")), 0.0);
        passes[row.at("pass")]++;
    }
    for (const std::string pass : {"scene", "flare.coarse", "flare.splat", "flare.resolve", "overlay", "tonemap", "total"})
        EXPECT_EQ(passes[pass], 2) << pass << " at both sizes\n" << r.output;
    const CliResult bad = runFlarelab({"bench", "frame", "--sizes", "1280x"});
    EXPECT_EQ(bad.exitCode, 1) << bad.output;
    EXPECT_NE(bad.output.find("--sizes"), std::string::npos) << bad.output;
}

} // namespace
} // namespace fl::test
