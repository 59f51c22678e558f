// Zemax files of the newer forms (written for these tests, tests/data/lenses): extended and extended odd
// aspheres (XDAT), the XASPHERE PARM form, flat aspheres, SURF numbering from 1; each read with its values
// checked against the file's text, converted to .lens and read back as the same lens.
#include "core/error.h"
#include "optics/paraxial.h"
#include "test_lenses.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fl::optics {
namespace {

Lens roundTrip(const Lens& lens, const std::string& name) {
    const std::string path = fl::test::makeTempDir("extended-roundtrip") + "/" + name + ".lens";
    writeLensNative(lens, path);
    return readLens(path);
}

TEST(LensIoExtended, ExtendedOddAsphereFromXdat) {
    const Lens lens = readLens(test::testData("good-xosphere.zmx"));
    ASSERT_EQ(lens.surfaces.size(), 3u);
    const Surface& s = lens.surfaces[1];
    EXPECT_EQ(s.kind, SurfaceKind::OddAsphere);
    EXPECT_EQ(s.radiusMm, 50.0);
    EXPECT_EQ(s.conic, -0.75);
    EXPECT_EQ(s.normRadiusMm, 10.0);
    ASSERT_EQ(s.extendedTermsMm.size(), 20u); // XDAT 1 = 20, the 20th term non-zero
    EXPECT_EQ(s.extendedTermsMm[0], 0.0);      // rho^1
    EXPECT_EQ(s.extendedTermsMm[1], 0.0125);   // rho^2 (XDAT 4)
    EXPECT_EQ(s.extendedTermsMm[7], 4.25e-6);  // rho^8 (XDAT 10)
    EXPECT_EQ(s.extendedTermsMm[19], 6.5e-11); // rho^20 (XDAT 22)
    EXPECT_TRUE(roundTrip(lens, "xosphere") == lens);
}

TEST(LensIoExtended, ExtendedAsphereScalesWithTheUnit) {
    // UNIT CM: radii, gaps, the normalisation radius and the terms (lengths) are all multiplied by 10.
    const Lens lens = readLens(test::testData("good-xasphere-cm.zmx"));
    const Surface& s = lens.surfaces[1];
    EXPECT_EQ(s.kind, SurfaceKind::ExtendedAsphere);
    EXPECT_DOUBLE_EQ(s.radiusMm, 50.0);
    EXPECT_DOUBLE_EQ(s.normRadiusMm, 11.0);
    ASSERT_EQ(s.extendedTermsMm.size(), 12u);
    EXPECT_DOUBLE_EQ(s.extendedTermsMm[0], 0.2);      // 0.02 cm of rho^2
    EXPECT_DOUBLE_EQ(s.extendedTermsMm[11], 3e-10);   // 3e-11 cm of rho^24
    EXPECT_DOUBLE_EQ(s.thicknessMm, 5.0);
    EXPECT_TRUE(roundTrip(lens, "xasphere") == lens);
    // The rho^2 term adds 2 A1 / R^2 to the paraxial curvature.
    EXPECT_DOUBLE_EQ(paraxialCurvature(s), 1.0 / 50.0 + 2.0 * 0.2 / (11.0 * 11.0));
}

TEST(LensIoExtended, ExtendedAsphereParmFormIsTheEvenAsphereLayout) {
    const Lens lens = readLens(test::testData("good-xasphere-parm.zmx"));
    const Surface& s = lens.surfaces[1];
    EXPECT_EQ(s.kind, SurfaceKind::Asphere);
    EXPECT_EQ(s.conic, -0.5);
    EXPECT_EQ(s.asphereCoefficients[1], 1.5e-5);   // PARM 2: r^4
    EXPECT_EQ(s.asphereCoefficients[2], -2.25e-8); // PARM 3: r^6
    ASSERT_EQ(lens.notes.size(), 1u);
    EXPECT_NE(lens.notes[0].find("PARM 1..8 read in the even-asphere layout"), std::string::npos);
    EXPECT_TRUE(roundTrip(lens, "xasphere-parm") == lens);
    // lens info states the interpretation.
    const fl::test::CliResult r = fl::test::runFlarelab({"lens", "info", test::testData("good-xasphere-parm.zmx")});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("even-asphere layout"), std::string::npos) << r.output;
}

TEST(LensIoExtended, FlatEvenAsphere) {
    const Lens lens = readLens(test::testData("good-flat-asphere.zmx"));
    const Surface& s = lens.surfaces[1];
    EXPECT_EQ(s.kind, SurfaceKind::Asphere);
    EXPECT_EQ(s.radiusMm, 0.0);
    EXPECT_EQ(s.asphereCoefficients[0], 0.01);
    // Sag of a plane plus the polynomial; paraxial power from the r^2 term alone: c = 2 a1.
    EXPECT_DOUBLE_EQ(surfaceSagMm(s, 3.0), 0.01 * 9.0 - 4e-6 * 81.0);
    EXPECT_DOUBLE_EQ(paraxialCurvature(s), 0.02);
    EXPECT_TRUE(roundTrip(lens, "flat-asphere") == lens);
    // The same lens as a sphere of radius 50 (c = 0.02) to first order: the same EFL.
    Lens sphere = readLens(test::testData("good-singlet.zmx"));
    EXPECT_NEAR(analyseParaxial(lens).eflMm, analyseParaxial(sphere).eflMm, 1e-9);
}

TEST(LensIoExtended, NumberingFromOne) {
    const Lens reference = readLens(test::testData("good-singlet.zmx"));
    for (const char* file : {"good-surf1.zmx", "good-surf1-image.zmx"}) {
        SCOPED_TRACE(file);
        const Lens lens = readLens(test::testData(file));
        EXPECT_TRUE(lens.surfaces == reference.surfaces); // no object surface; the image plane not a surface
        EXPECT_EQ(lens.surfaces.back().thicknessMm, 90.0); // the last DISZ: the gap to the image
        EXPECT_TRUE(roundTrip(lens, "surf1") == lens);
    }
}

TEST(LensIoExtended, ConvertCommandWritesTheSameLens) {
    for (const char* file : {"good-xosphere.zmx", "good-xasphere-cm.zmx", "good-flat-asphere.zmx", "good-surf1.zmx"}) {
        SCOPED_TRACE(file);
        const std::string out = fl::test::makeTempDir("extended-convert") + "/out.lens";
        const fl::test::CliResult r = fl::test::runFlarelab({"lens", "convert", test::testData(file), out});
        ASSERT_EQ(r.exitCode, 0) << r.output;
        EXPECT_TRUE(readLens(out).surfaces == readLens(test::testData(file)).surfaces);
    }
}

TEST(LensIoExtended, NativeRefusesMisplacedKeys) {
    const std::string dir = fl::test::makeTempDir("extended-bad");
    const struct {
        const char* text;
        int line;
        const char* words;
    } cases[] = {
        {"flarelab-lens 1\nname x\nsurface odd_asphere\n  radius_mm 50\n  terms 0 1e-3\n  thickness_mm 5\n"
         "  medium 1.5\n  semi_aperture_mm 10\n",
         3, "without norm_radius_mm"},
        {"flarelab-lens 1\nname x\nsurface spherical\n  radius_mm 50\n  terms 0 1e-3\n", 5,
         "'terms' on a surface that is not an extended asphere"},
        {"flarelab-lens 1\nname x\nsurface extended_asphere\n  radius_mm 50\n  norm_radius_mm 0\n  terms 1e-3\n"
         "  thickness_mm 5\n  medium 1.5\n  semi_aperture_mm 10\n",
         0, "normalisation radius"},
    };
    int k = 0;
    for (const auto& c : cases) {
        const std::string path = dir + "/bad" + std::to_string(k++) + ".lens";
        {
            std::ofstream out(path);
            out << c.text;
        }
        try {
            readLens(path);
            ADD_FAILURE() << "no error for " << c.text;
        } catch (const UserError& e) {
            const std::string what = e.what();
            const std::string prefix = path + (c.line > 0 ? ":" + std::to_string(c.line) + ": " : ": ");
            EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
            EXPECT_NE(what.find(c.words), std::string::npos) << what;
        }
    }
}

TEST(LensList, SortsByFocalLengthAndListsRefusals) {
    namespace fs = std::filesystem;
    const fs::path dir = fl::test::makeTempDir("lens-list");
    fs::create_directories(dir / "nested");
    fs::copy_file(test::testData("good-xosphere.zmx"), dir / "b.zmx", fs::copy_options::overwrite_existing);
    fs::copy_file(test::testData("bad-xdat-truncated.zmx"), dir / "bad.zmx", fs::copy_options::overwrite_existing);
    fs::copy_file(fl::test::repoPath("lenses/dgauss-50mm.lens"), dir / "nested" / "a.lens", fs::copy_options::overwrite_existing);
    fs::copy_file(fl::test::repoPath("lenses/sigma-14-24mm-f2.8-dg-dn-art.lens"), dir / "c.lens",
                  fs::copy_options::overwrite_existing);
    std::ofstream(dir / "notes.txt") << "not a lens\n";
    const fl::test::CliResult r = fl::test::runFlarelab({"lens", "list", "--json", dir.string()});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    ASSERT_EQ(j.size(), 4u); // notes.txt is not a lens file
    // Sorted by EFL: the Sigma (14.5), the double Gauss (50.4), the test singlet (about 96); the refusal last.
    EXPECT_NE(j[0].at("file").get<std::string>().find("c.lens"), std::string::npos);
    EXPECT_NEAR(j[0].at("efl_mm").get<double>(), 14.50, 0.01);
    EXPECT_EQ(j[0].at("aspheric_surfaces").get<int>(), 5);
    EXPECT_EQ(j[0].at("ghosts").get<int>(), 465);
    EXPECT_NE(j[1].at("file").get<std::string>().find("a.lens"), std::string::npos);
    EXPECT_NE(j[2].at("file").get<std::string>().find("b.zmx"), std::string::npos);
    EXPECT_LT(j[1].at("efl_mm").get<double>(), j[2].at("efl_mm").get<double>());
    const std::string error = j[3].at("error").get<std::string>();
    EXPECT_NE(error.find((dir / "bad.zmx").string() + ":23: "), std::string::npos) << error;
    // The table: one row per lens, the refusal with its file:line, the counts.
    const fl::test::CliResult t = fl::test::runFlarelab({"lens", "list", dir.string()});
    ASSERT_EQ(t.exitCode, 0) << t.output;
    EXPECT_NE(t.output.find("4 lens files, 3 read, 1 refused"), std::string::npos) << t.output;
    EXPECT_NE(t.output.find("bad.zmx:23: "), std::string::npos) << t.output;
    // Not a folder: bad input.
    EXPECT_EQ(fl::test::runFlarelab({"lens", "list", (dir / "b.zmx").string()}).exitCode, 1);
}

} // namespace
} // namespace fl::optics
