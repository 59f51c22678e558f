// IES files authored here with known values.
#include "scene/ies.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace fl::scene;

namespace {

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}

// Type C, bilateral (0..180), 3 vertical x 3 horizontal, multiplier 2, ballast 1.
const char* kBilateral = R"(IESNA:LM-63-2002
[TEST] authored for flarelab
[MANUFAC] none
TILT=NONE
1 1000 2.0 3 3 1 2 0.1 0.1 0.0
1.0 1.0 50
0 45 90
0 90 180
100 50 10
200 100 20
300 150 30
)";

std::string errorOf(const std::string& text, const std::string& name = "t.ies") {
    try {
        parseIes(linesOf(text), name);
    } catch (const fl::UserError& e) {
        return e.what();
    }
    return "no error";
}

} // namespace

TEST(Ies, ValuesAtFileAnglesTimesMultiplier) {
    IesProfile p = parseIes(linesOf(kBilateral), "t.ies");
    EXPECT_EQ(p.version, "LM-63-2002");
    ASSERT_EQ(p.verticalDeg.size(), 3u);
    ASSERT_EQ(p.horizontalDeg.size(), 3u);
    EXPECT_DOUBLE_EQ(p.candelaAt(0, 0), 200.0);
    EXPECT_DOUBLE_EQ(p.candelaAt(45, 0), 100.0);
    EXPECT_DOUBLE_EQ(p.candelaAt(90, 90), 40.0);
    EXPECT_DOUBLE_EQ(p.candelaAt(45, 180), 300.0);
    EXPECT_DOUBLE_EQ(p.maxCandela, 600.0);
    // Bilinear between grid points: v 22.5, h 45: ((200+100)/2 + (400+200)/2) / 2 = 225
    EXPECT_DOUBLE_EQ(p.candelaAt(22.5, 45), 225.0);
    // Mirrored: 270 = 90, 200 = 160
    EXPECT_DOUBLE_EQ(p.candelaAt(45, 270), p.candelaAt(45, 90));
    EXPECT_DOUBLE_EQ(p.candelaAt(30, 200), p.candelaAt(30, 160));
    // Outside the measured vertical range (0..90): zero.
    EXPECT_EQ(p.candelaAt(120, 0), 0.0);
}

TEST(Ies, BallastFactorAndOlderVersions) {
    std::string text = kBilateral;
    text.replace(text.find("1.0 1.0 50"), 10, "0.5 1.0 50");
    text.replace(0, text.find('\n'), "IESNA91");
    IesProfile p = parseIes(linesOf(text), "t.ies");
    EXPECT_EQ(p.version, "IESNA91");
    EXPECT_DOUBLE_EQ(p.candelaAt(0, 0), 100.0);   // 100 * 2 * 0.5
    // No version line at all (LM-63-1986), commas as separators.
    text = "Some luminaire\nTILT=NONE\n1, -1, 1, 2, 1, 1, 2, 0, 0, 0\n1 1 10\n0 90\n0\n500 250\n";
    p = parseIes(linesOf(text), "old.ies");
    EXPECT_EQ(p.version, "");
    EXPECT_DOUBLE_EQ(p.candelaAt(45, 123), 375.0);  // axially symmetric
}

TEST(Ies, SymmetryCases) {
    // Quadrant (0..90): h = 0 -> 100, h = 90 -> 200 (v = 0..90 constant).
    std::string quad = "IES:LM-63-2019\nTILT=NONE\n1 -1 1 2 2 1 2 0 0 0\n1 1 1\n0 90\n0 90\n100 100\n200 200\n";
    IesProfile q = parseIes(linesOf(quad), "q.ies");
    EXPECT_DOUBLE_EQ(q.candelaAt(10, 90), 200.0);
    EXPECT_DOUBLE_EQ(q.candelaAt(10, 180), 100.0);  // mirrored through 90
    EXPECT_DOUBLE_EQ(q.candelaAt(10, 270), 200.0);
    EXPECT_DOUBLE_EQ(q.candelaAt(10, 135), 150.0);
    EXPECT_DOUBLE_EQ(q.candelaAt(10, 315), 150.0);
    // Full (0..360): wraps at 360.
    std::string full = "IESNA:LM-63-1995\nTILT=NONE\n1 -1 1 1 4 1 2 0 0 0\n1 1 1\n0\n0 120 240 360\n"
                       "10\n40\n70\n10\n";
    IesProfile f = parseIes(linesOf(full), "f.ies");
    EXPECT_DOUBLE_EQ(f.candelaAt(0, 60), 25.0);
    EXPECT_DOUBLE_EQ(f.candelaAt(0, 300), 40.0);
    EXPECT_DOUBLE_EQ(f.candelaAt(0, -60), 40.0);
}

TEST(Ies, DirectionsAndTable) {
    IesProfile p = parseIes(linesOf(kBilateral), "t.ies");
    // Straight down the aim (-Z) is vertical 0; +Y at 90 degrees from the aim is (v 90, h 90).
    EXPECT_DOUBLE_EQ(p.candelaInDirection({0, 0, -1}), 200.0);
    EXPECT_NEAR(p.candelaInDirection({0, 1, 0}), 40.0, 1e-9);
    EXPECT_NEAR(p.candelaInDirection({-1, 0, -1}), 300.0, 1e-9);
    IesTable t = makeIesTable(p, 181, 361);
    ASSERT_EQ(t.verticalCount, 181);
    ASSERT_EQ(t.horizontalCount, 361);
    EXPECT_FLOAT_EQ(t.candela[0], 200.0f);
    EXPECT_FLOAT_EQ(t.candela[180 * 181 + 45], 300.0f);  // h 180, v 45
    EXPECT_FLOAT_EQ(t.candela[90 * 181 + 90], 40.0f);
    EXPECT_FLOAT_EQ(t.candela[91], 0.0f);                 // beyond 90 degrees
    EXPECT_FLOAT_EQ(t.maxCandela, 600.0f);
}

TEST(Ies, TypeB) {
    // Type B, H -90..90, V 0..90 (mirrored to -90..0): peak on the aim.
    std::string b = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 3 2 2 0 0 0\n1 1 1\n0 90\n-90 0 90\n"
                    "0 0\n1000 0\n500 0\n";
    IesProfile p = parseIes(linesOf(b), "b.ies");
    EXPECT_EQ(p.type, IesPhotometricType::B);
    EXPECT_DOUBLE_EQ(p.candelaInDirection({0, 0, -1}), 1000.0);
    EXPECT_NEAR(p.candelaInDirection({1, 0, -1}), 750.0, 1e-9);   // H = +45
    EXPECT_NEAR(p.candelaInDirection({0, -1, -1}), 500.0, 1e-9);  // V = -45 mirrored
}

TEST(Ies, TiltInclude) {
    std::string t = "IESNA:LM-63-2002\nTILT=INCLUDE\n1\n3\n0 45 90\n1 0.9 0.8\n"
                    "1 -1 1 1 1 1 2 0 0 0\n1 1 1\n0\n0\n42\n";
    IesProfile p = parseIes(linesOf(t), "tilt.ies");
    EXPECT_EQ(p.tiltFactors.size(), 3u);
    EXPECT_DOUBLE_EQ(p.candelaAt(0, 0), 42.0);
}

TEST(Ies, MalformedFilesNameFileAndLine) {
    std::string truncated = kBilateral;
    truncated.erase(truncated.rfind("300"));
    EXPECT_EQ(errorOf(truncated), "t.ies:10: truncated: file ends where candela value 7 of 9 was expected");
    // Counts say 4 vertical angles, the data has 3: the values run short.
    std::string wrongCount = kBilateral;
    wrongCount.replace(wrongCount.find("2.0 3 3"), 7, "2.0 4 3");
    EXPECT_NE(errorOf(wrongCount).find("t.ies:"), std::string::npos);
    // Counts say 2 horizontal angles: numbers left over.
    std::string tooFew = kBilateral;
    tooFew.replace(tooFew.find("2.0 3 3"), 7, "2.0 3 2");
    EXPECT_NE(errorOf(tooFew).find("t.ies:10: 4 numbers after"), std::string::npos) << errorOf(tooFew);
    std::string badTilt = kBilateral;
    badTilt.replace(badTilt.find("TILT=NONE"), 9, "TILT=");
    EXPECT_EQ(errorOf(badTilt), "t.ies:4: bad TILT line: no value after '=' (expected NONE or INCLUDE)");
    std::string tiltFile = kBilateral;
    tiltFile.replace(tiltFile.find("TILT=NONE"), 9, "TILT=lamp.tlt");
    EXPECT_NE(errorOf(tiltFile).find("t.ies:4: TILT=lamp.tlt"), std::string::npos);
    std::string noTilt = "IESNA:LM-63-2002\n[TEST] x\n";
    EXPECT_EQ(errorOf(noTilt), "t.ies:2: no TILT= line");
    std::string notNumber = kBilateral;
    notNumber.replace(notNumber.find("200 100 20"), 3, "2OO");
    EXPECT_EQ(errorOf(notNumber), "t.ies:10: '2OO' is not a number (candela value 4 of 9)");
    std::string typeA = kBilateral;
    typeA.replace(typeA.find("3 3 1 2"), 7, "3 3 3 2");
    EXPECT_EQ(errorOf(typeA), "t.ies:5: photometric type A (3) is not supported");
    std::string decreasing = kBilateral;
    decreasing.replace(decreasing.find("0 45 90"), 7, "0 95 90");
    EXPECT_NE(errorOf(decreasing).find("t.ies:7: vertical angles must increase"), std::string::npos);
}

TEST(Ies, FilesOnDiskInTestData) {
    try {
        loadIes(std::string(FLARELAB_TEST_DATA) + "/scene/truncated.ies");
        FAIL() << "no error";
    } catch (const fl::UserError& e) {
        EXPECT_NE(std::string(e.what()).find("truncated.ies:"), std::string::npos) << e.what();
    }
    EXPECT_THROW(loadIes("/nonexistent/x.ies"), fl::UserError);
}

// Counts are checked against the documented maxima and the numbers the file holds before the table is
// allocated: 100000 x 100000 angles asked for 80 GB (std::bad_alloc, exit 4) where a file:line error is due.
TEST(Ies, AngleCountsBeyondTheLimitOrTheFileAreRefusedBeforeAllocating) {
    const std::string huge = errorOf("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1.0 100000 100000 1 2 0.1 0.1 0.0\n1.0 1.0 50\n0 1 2\n");
    EXPECT_EQ(huge, "t.ies:3: number of vertical angles is 100000, more than the maximum 3601 (see the README, "
                    "file formats)");
    // Within the per-axis maximum, but the table would exceed the maximum number of candela values.
    const std::string table = errorOf("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1.0 3000 3000 1 2 0.1 0.1 0.0\n1.0 1.0 50\n");
    EXPECT_NE(table.find("t.ies:3: the number of candela values (vertical x horizontal angles) is 9000000, more than "
                         "the maximum 2000000"),
              std::string::npos)
        << table;
    // Allowed counts, but the file holds far fewer numbers than they announce.
    const std::string shortFile = errorOf("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1.0 1000 1000 1 2 0.1 0.1 0.0\n1.0 1.0 50\n0 1 2\n");
    EXPECT_EQ(shortFile, "t.ies:5: truncated: file ends where vertical angle 4 of 1000 was expected");
    const std::string tilt = errorOf("IESNA:LM-63-2002\nTILT=INCLUDE\n1\n3000\n0 1 2\n");
    EXPECT_NE(tilt.find("truncated: the TILT angles and factors need 6000 numbers"), std::string::npos) << tilt;
}

// Negative (or zero) multipliers and ballast factors were taken as they came: negative candela everywhere.
TEST(Ies, NegativeMultiplierOrBallastFactorIsAnError) {
    std::string text = kBilateral;
    std::string negMultiplier = text;
    negMultiplier.replace(negMultiplier.find("1 1000 2.0"), 10, "1 1000 -2.0");
    EXPECT_EQ(errorOf(negMultiplier), "t.ies:5: the candela multiplier must be > 0, not -2.000000");
    std::string negBallast = text;
    negBallast.replace(negBallast.find("1.0 1.0 50"), 10, "-1.0 1.0 50");
    EXPECT_EQ(errorOf(negBallast), "t.ies:6: the ballast factor must be > 0, not -1.000000");
}

// Found by fuzzing (tests/fuzz/corpus/ies): a ballast factor of 1.3e89 made every value finite as a double
// and Inf in the float table the GPU samples.
TEST(Ies, ScaledCandelaBeyondTheMaximumIsAnError) {
    std::string text = kBilateral;
    text.replace(text.find("1.0 1.0 50"), 10, "1e89 1.0 50");
    EXPECT_NE(errorOf(text).find("t.ies:9: candela value x multiplier x ballast factor = "), std::string::npos)
        << errorOf(text);
}
