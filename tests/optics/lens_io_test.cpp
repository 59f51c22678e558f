// Lens files: the native round trip, the library against its original files, and every class of bad input
// through the parser API and through `flarelab lens info` (message "file:line: what", exit code 1).
#include "core/error.h"
#include "optics/paraxial.h"
#include "test_lenses.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace fl::optics {
namespace {

const char* kLibrary[] = {"nikon-28-75mm.lens", "angenieux.lens", "dgauss-50mm.lens",
                          "arri-zeiss-master-prime-100mm-t1.3.lens", "canon-ef-200mm-f2.8l-ii.lens",
                          "leica-apo-summicron-m-35mm-f2-asph.lens", "nikon-af-fisheye-10.5mm-f2.8g.lens",
                          "nikon-af-s-24-70mm-f2.8g.lens", "nikon-af-s-50mm-f1.4g.lens",
                          "sony-sonnar-fe-55mm-f1.8-za.lens", "zeiss-planar-50mm-f1.4.lens",
                          "sigma-14-24mm-f2.8-dg-dn-art.lens", "zeiss-otus-ml-50mm-f1.4.lens"};

TEST(LensIo, NativeRoundTripIsExact) {
    for (const char* file : kLibrary) {
        SCOPED_TRACE(file);
        const Lens lens = test::libraryLens(file);
        const std::string text = formatLensNative(lens);
        const Lens again = parseLensNative(TextFile{"again.lens", [&] {
            std::vector<std::string> lines;
            size_t start = 0;
            for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) lines.push_back(text.substr(start, nl - start));
            return lines;
        }()});
        EXPECT_TRUE(again == lens);
        EXPECT_EQ(formatLensNative(again), text);
    }
}

TEST(LensIo, RoundTripKeepsAwkwardNumbersAndCoatings) {
    Lens lens = readLens(test::testData("good-singlet.csv"));
    lens.surfaces[1].radiusMm = 0.1 + 0.2; // not representable in few digits
    lens.surfaces[1].kind = SurfaceKind::Asphere;
    lens.surfaces[1].conic = -1.0 / 3.0;
    lens.surfaces[1].asphereCoefficients = {0, 1e-5 / 3.0, -2.5e-9, 1e-300, 0, 0, 0, 7e-22};
    lens.surfaces[2].coating = Coating{CoatingKind::Multilayer, 550.0, 1.38, 0.0, {{1.38, 99.63}, {2.1, 65.5}}};
    lens.sensorDistanceMm = 47.123456789012345;
    lens.coatingThicknessOffsetNm = -3.25;
    const std::string dir = fl::test::makeTempDir("roundtrip");
    const std::string path = dir + "/x.lens";
    writeLensNative(lens, path);
    const Lens again = readLens(path);
    EXPECT_TRUE(again == lens);
    EXPECT_EQ(again.surfaces[1].radiusMm, 0.1 + 0.2);
}

TEST(LensIo, LibraryMatchesItsOriginalFiles) {
    const struct {
        const char* lens;
        const char* original;
        int config;
    } pairs[] = {{"nikon-28-75mm.lens", "tables/nikon-28-75mm-us5835272.csv", 1},
                 {"angenieux.lens", "tables/angenieux-us2701982.csv", 1},
                 {"dgauss-50mm.lens", "pbrt/dgauss.50mm.dat", 1},
                 {"sony-sonnar-fe-55mm-f1.8-za.lens", "zmx/sony-sonnar-fe-55mm-f1.8-za.zmx", 1},
                 {"leica-apo-summicron-m-35mm-f2-asph.lens", "zmx/leica-apo-summicron-m-35mm-f2-asph.zmx", 1},
                 {"nikon-af-s-24-70mm-f2.8g-config3.lens", "zmx/nikon-af-s-24-70mm-f2.8g.zmx", 3},
                 {"sigma-14-24mm-f2.8-dg-dn-art.lens", "patents/sigma-14-24mm-f2.8-dg-dn-art-jp2020042221.zmx", 1},
                 {"zeiss-otus-ml-50mm-f1.4.lens", "patents/zeiss-otus-ml-50mm-f1.4-jp2026105585.zmx", 1}};
    for (const auto& p : pairs) {
        SCOPED_TRACE(p.lens);
        const Lens native = test::libraryLens(p.lens);
        const Lens original = readLens(fl::test::repoPath(std::string("lenses/source/") + p.original), {p.config});
        EXPECT_TRUE(native.surfaces == original.surfaces);
    }
}

TEST(LensIo, ZemaxDetails) {
    const Lens lens = readLens(test::testData("good-singlet.zmx"));
    const Lens utf16 = readLens(test::testData("good-singlet-utf16.zmx"));
    EXPECT_TRUE(lens.surfaces == utf16.surfaces);
    EXPECT_EQ(lens.name, "test singlet");
    EXPECT_EQ(lens.nominalFNumber, 4.0);
    ASSERT_EQ(lens.surfaces.size(), 3u);
    EXPECT_TRUE(lens.surfaces[0].isStop());
    EXPECT_EQ(lens.surfaces[0].semiApertureMm, 8.0);
    EXPECT_EQ(lens.surfaces[1].radiusMm, 50.0);
    EXPECT_EQ(lens.surfaces[1].mediumAfter, (Medium{1.5168, 64.17}));
    EXPECT_EQ(lens.surfaces[2].radiusMm, -200.0);
    // Even aspheres: PARM 2 is the r^4 coefficient.
    const Lens sony = readLens(fl::test::repoPath("lenses/source/zmx/sony-sonnar-fe-55mm-f1.8-za.zmx"));
    EXPECT_EQ(sony.surfaces[5].kind, SurfaceKind::Asphere);
    EXPECT_EQ(sony.surfaces[5].asphereCoefficients[1], 4.72026E-06);
    EXPECT_EQ(sony.surfaces[5].asphereCoefficients[0], 0.0);
}

struct BadInput {
    const char* file;
    int line; // 0: no line in the message
    const char* words;
};

const BadInput kBad[] = {
    {"bad-catalogue-glass.zmx", 24, "catalogue glass 'N-BK7'"},
    {"bad-mirror.zmx", 24, "mirrors are not supported"},
    {"bad-negative-index.zmx", 24, "negative index"},
    {"bad-negative-thickness.zmx", 30, "negative thickness"},
    {"bad-xosphere-no-xdat.zmx", 19, "XOSPHERE without XDAT 1"},
    {"bad-xdat-truncated.zmx", 23, "truncated XDAT list"},
    {"bad-xdat-count.zmx", 28, "the term count does not match the XDAT lines"},
    {"bad-xdat-norm.zmx", 24, "normalisation radius) must be > 0"},
    {"bad-xdat-comma.zmx", 26, "decimal commas"},
    {"bad-decimal-comma.zmx", 21, "decimal commas"},
    {"bad-number.zmx", 23, "malformed number '5.0x'"},
    {"bad-unit.zmx", 4, "unsupported lens unit 'FT'"},
    {"bad-missing-value.zmx", 23, "DISZ without a value"},
    {"bad-missing-diam.zmx", 19, "missing semi-diameter"},
    {"bad-columns.dat", 3, "expected 4 numbers"},
    {"bad-stop-radius.dat", 3, "must have radius 0"},
    {"bad-number.dat", 2, "decimal commas"},
    {"bad-decimal-comma.csv", 4, "decimal commas"},
    {"bad-columns.csv", 4, "expected 7 columns"},
    {"bad-missing-nd.csv", 2, "missing nd"},
    {"bad-kind.csv", 3, "unknown kind 'mirror'"},
    {"bad-no-header.csv", 1, "header row"},
    {"bad-keyword.lens", 8, "unknown keyword 'colour'"},
    {"bad-missing-thickness.lens", 3, "without thickness_mm"},
    {"bad-header.lens", 1, "flarelab-lens 1"},
    {"bad-number.lens", 5, "malformed number '1,5'"},
    {"bad-extension.txt", 0, "unknown lens format"},
    {"does-not-exist.zmx", 0, "not found"},
};

std::string expectedPrefix(const BadInput& b) {
    return test::testData(b.file) + (b.line > 0 ? ":" + std::to_string(b.line) + ": " : ": ");
}

TEST(LensIo, BadInputThroughTheParser) {
    for (const BadInput& b : kBad) {
        SCOPED_TRACE(b.file);
        try {
            readLens(test::testData(b.file));
            ADD_FAILURE() << "no error";
        } catch (const UserError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(expectedPrefix(b), 0), 0u) << what;
            EXPECT_NE(what.find(b.words), std::string::npos) << what;
        }
    }
}

TEST(LensIo, BadInputThroughTheCommandLine) {
    for (const BadInput& b : kBad) {
        SCOPED_TRACE(b.file);
        const fl::test::CliResult r = fl::test::runFlarelab({"lens", "info", test::testData(b.file)});
        EXPECT_EQ(r.exitCode, 1) << r.output;
        EXPECT_NE(r.output.find(expectedPrefix(b)), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(b.words), std::string::npos) << r.output;
    }
}

TEST(LensIo, ConfigOutOfRange) {
    const std::string zmx = fl::test::repoPath("lenses/source/zmx/nikon-af-s-24-70mm-f2.8g.zmx");
    EXPECT_THROW(readLens(zmx, {4}), UserError);
    EXPECT_THROW(readLens(test::testData("good-singlet.zmx"), {2}), UserError);
    const fl::test::CliResult r = fl::test::runFlarelab({"lens", "info", zmx, "--config", "4"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("out of range 1..3"), std::string::npos) << r.output;
}

TEST(LensIo, InfoJson) {
    const fl::test::CliResult r = fl::test::runFlarelab({"lens", "info", "--json", fl::test::repoPath("lenses/nikon-28-75mm.lens")});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_NEAR(j.at("efl_mm").get<double>(), 28.90, 0.005);
    EXPECT_NEAR(j.at("bfl_mm").get<double>(), 39.68, 0.005);
    EXPECT_GT(j.at("fnumber").get<double>(), 1.0);
    EXPECT_EQ(j.at("surfaces").get<int>(), 27);
    EXPECT_EQ(j.at("stop_index").get<int>(), 14);
    EXPECT_EQ(j.at("ghosts").get<int>(), 351);
    const fl::test::CliResult z = fl::test::runFlarelab(
        {"lens", "info", "--json", "--config", "2", fl::test::repoPath("lenses/source/zmx/nikon-af-s-24-70mm-f2.8g.zmx")});
    ASSERT_EQ(z.exitCode, 0) << z.output;
    EXPECT_NEAR(nlohmann::json::parse(z.output).at("efl_mm").get<double>(), 51.99, 0.05);
}

TEST(LensIo, ConvertWritesTheSameLens) {
    const std::string dir = fl::test::makeTempDir("convert");
    const std::string out = dir + "/angenieux.lens";
    const fl::test::CliResult r =
        fl::test::runFlarelab({"lens", "convert", fl::test::repoPath("lenses/source/tables/angenieux-us2701982.csv"), out});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(readLens(out).surfaces == test::libraryLens("angenieux.lens").surfaces);
    EXPECT_EQ(fl::test::runFlarelab({"lens", "convert", test::testData("bad-kind.csv"), dir + "/x.lens"}).exitCode, 1);
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.lens"));
}

} // namespace
} // namespace fl::optics

namespace fl::optics {
namespace {

TEST(LensDraw, SvgAndPng) {
    const std::string dir = fl::test::makeTempDir("draw");
    const std::string lens = fl::test::repoPath("lenses/nikon-28-75mm.lens");
    fl::test::CliResult r = fl::test::runFlarelab({"lens", "draw", lens, "--out", dir + "/n.svg", "--ghost", "14,9"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::ifstream svg(dir + "/n.svg");
    const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 60); // surfaces, edges, rays
    r = fl::test::runFlarelab({"lens", "draw", lens, "--out", dir + "/n.png", "--field-deg", "10"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_GT(std::filesystem::file_size(dir + "/n.png"), 1000u);
    EXPECT_EQ(fl::test::runFlarelab({"lens", "draw", lens, "--out", dir + "/n.jpg"}).exitCode, 1);
    EXPECT_EQ(fl::test::runFlarelab({"lens", "draw", lens, "--out", dir + "/n.svg", "--ghost", "15,2"}).exitCode, 1);
}

TEST(ReferenceCli, WritesExrAndRejectsBadValues) {
    const std::string dir = fl::test::makeTempDir("ref");
    const std::string lens = fl::test::repoPath("lenses/dgauss-50mm.lens");
    fl::test::CliResult r = fl::test::runFlarelab({"reference", "ghosts", "--lens", lens, "--sun-deg", "5,2", "--rays", "2000",
                                                   "--out", dir + "/r.exr", "--ghost", "3,2", "--width", "64"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(std::filesystem::exists(dir + "/r.exr"));
    EXPECT_NE(r.output.find("ETA"), std::string::npos);
    EXPECT_EQ(fl::test::runFlarelab({"reference", "ghosts", "--lens", lens, "--sun-deg", "5;2", "--rays", "10", "--out", dir + "/x.exr"}).exitCode, 1);
    EXPECT_EQ(fl::test::runFlarelab({"reference", "ghosts", "--lens", lens, "--sun-deg", "95,0", "--rays", "10", "--out", dir + "/x.exr"}).exitCode, 1);
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
}

} // namespace
} // namespace fl::optics

namespace fl::optics {
namespace {

// The first `bytes` bytes of a file as a TextFile (lines as readTextFile would split them).
TextFile firstBytes(const std::string& path, size_t bytes, const std::string& name) {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.resize(std::min(bytes, text.size()));
    TextFile file{name, {}};
    std::string line;
    for (char c : text) {
        if (c == '\n') {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            file.lines.push_back(line);
            line.clear();
        } else {
            line += c;
        }
    }
    if (!line.empty()) file.lines.push_back(line);
    return file;
}

std::string zemaxError(const TextFile& file) {
    try {
        parseLensZemax(file, 1);
    } catch (const UserError& e) {
        return e.what();
    }
    return "no error";
}

// The first 1,500 bytes of the 16-surface Zeiss Planar end inside SURF 2: they read as a one-surface lens
// of EFL 62 mm without a word. Now the block cut short is named; cuts between two blocks cannot be told
// from a shorter lens (docs/HARDENING.md).
TEST(LensIo, ZemaxFileCutShortIsRefused) {
    const std::string planar = fl::test::repoPath("lenses/source/zmx/zeiss-planar-50mm-f1.4.zmx");
    const std::string cut = zemaxError(firstBytes(planar, 1500, "cut.zmx"));
    EXPECT_NE(cut.find("the file ends inside SURF 2, which lacks the"), std::string::npos) << cut;
    EXPECT_NE(cut.find("the file seems cut short"), std::string::npos) << cut;
    // Cut right after a SURF line: the last surface has none of its rows.
    TextFile bare = firstBytes(planar, 1500, "bare.zmx");
    while (bare.lines.back().rfind("SURF", 0) != 0) bare.lines.pop_back();
    const std::string none = zemaxError(bare);
    EXPECT_NE(none.find("bare.zmx:" + std::to_string(bare.lines.size()) + ": the file ends inside SURF 2"),
              std::string::npos)
        << none;
    // Whole files still read, also those that end inside their image surface's block.
    EXPECT_EQ(zemaxError(firstBytes(planar, 1 << 20, "whole.zmx")), "no error");
    EXPECT_EQ(readLens(test::testData("good-singlet.zmx")).surfaces.size(), 3u);
    for (const char* f : {"canon-ef-200mm-f2.8l-ii.zmx", "leica-apo-summicron-m-35mm-f2-asph.zmx",
                          "nikon-af-fisheye-10.5mm-f2.8g.zmx", "sony-sonnar-fe-55mm-f1.8-za.zmx"})
        EXPECT_EQ(zemaxError(firstBytes(fl::test::repoPath(std::string("lenses/source/zmx/") + f), 1 << 20, f)),
                  "no error");
}

} // namespace
} // namespace fl::optics

namespace fl::optics {
namespace {

TextFile linesOfText(const std::string& name, const std::string& text) {
    TextFile file{name, {}};
    for (size_t start = 0, nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
        file.lines.push_back(text.substr(start, nl - start));
    return file;
}

// Found by fuzzing (tests/fuzz/corpus/lens_native): conic and asphere rows on a spherical surface were read,
// ignored by the tracer and dropped on writing, so the file meant something else than it said.
TEST(LensIo, AsphereRowsOnANonAsphereSurfaceAreAnError) {
    const std::string body = "flarelab-lens 1\nsurface spherical\n radius_mm 50\n thickness_mm 5\n medium 1.5 60\n"
                             " semi_aperture_mm 10\n ROW\nsurface spherical\n radius_mm -200\n thickness_mm 40\n"
                             " medium air\n semi_aperture_mm 10\n";
    for (const std::string row : {"conic -0.5", "asphere 0 1e-5 0 0 0 0 0 0"}) {
        std::string text = body;
        text.replace(text.find("ROW"), 3, row);
        try {
            parseLensNative(linesOfText("a.lens", text));
            FAIL() << row;
        } catch (const UserError& e) {
            EXPECT_EQ(std::string(e.what()), "a.lens:7: '" + row.substr(0, row.find(' ')) +
                                                 "' on a spherical surface (write 'surface asphere')");
        }
    }
}

} // namespace
} // namespace fl::optics
