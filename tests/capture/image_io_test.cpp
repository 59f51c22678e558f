// EXR and PNG files: every value survives a round trip; interrupted writes leave no file behind.
#include "capture/atomic_file.h"
#include "capture/image_io.h"
#include "core/error.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <Imath/half.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace fl::test {
namespace {

std::vector<float> randomPixels(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(-2.0f, 60000.0f);
    std::vector<float> v(size_t(w) * h * 4);
    for (float& x : v)
        x = dist(rng);
    return v;
}

TEST(Exr, FloatRoundTripIsExactForEveryValueAndLayer) {
    const int w = 37, h = 23;
    std::vector<float> beauty = randomPixels(w, h, 1), flare = randomPixels(w, h, 2);
    std::string path = makeTempDir("exr") + "/f.exr";
    writeExr(path, w, h, {{"", beauty.data()}, {"flare", flare.data()}}, {{"flarelab.scene", "x"}},
             ExrPixelType::Float);
    ExrImage img = readExr(path);
    ASSERT_EQ(img.width, w);
    ASSERT_EQ(img.height, h);
    ASSERT_EQ(img.layers.size(), 2u);
    EXPECT_EQ(img.attributes["flarelab.scene"], "x");
    EXPECT_EQ(img.rgba[""], beauty);
    EXPECT_EQ(img.rgba["flare"], flare);
}

TEST(Exr, HalfRoundTripEqualsHalfRounding) {
    const int w = 16, h = 9;
    std::vector<float> pixels = randomPixels(w, h, 3);
    std::string path = makeTempDir("exr") + "/h.exr";
    writeExr(path, w, h, {{"", pixels.data()}}, {});
    ExrImage img = readExr(path);
    for (size_t i = 0; i < pixels.size(); ++i)
        ASSERT_EQ(img.rgba[""][i], float(Imath::half(pixels[i]))) << i;
}

TEST(Png, RoundTripIsExact) {
    const int w = 31, h = 17;
    std::vector<uint8_t> rgba(size_t(w) * h * 4);
    for (size_t i = 0; i < rgba.size(); ++i)
        rgba[i] = uint8_t((i * 37 + 11) % 256);
    std::string path = makeTempDir("png") + "/p.png";
    writePng(path, w, h, rgba);
    PngImage img = readPng(path);
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.height, h);
    EXPECT_EQ(img.rgba8, rgba);
}

TEST(AtomicFile, FailedWriteLeavesNoFile) {
    std::string dir = makeTempDir("atomic");
    std::string path = dir + "/out.exr";
    EXPECT_THROW(writeAtomically(path,
                                 [](const std::string& temp) {
                                     FILE* f = fopen(temp.c_str(), "wb");
                                     fputs("partial", f);
                                     fclose(f);
                                     throw std::runtime_error("interrupted");
                                 }),
                 std::runtime_error);
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Exr, MissingFileNamesThePath) {
    try {
        readExr("/nonexistent/x.exr");
        FAIL();
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/x.exr"), std::string::npos);
    }
}

} // namespace
} // namespace fl::test

namespace fl {
namespace {

// Found by fuzzing (tests/fuzz/corpus/env_exr): OpenEXR allocates a string attribute of the size the file
// states before reading it; a 2 KB file asked for 2 GB and took seconds. The header walk refuses it first.
TEST(Exr, AttributeLargerThanTheFileIsRefusedBeforeOpenExrReadsIt) {
    const std::string dir = test::makeTempDir("exr-attribute");
    std::string bytes("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
    bytes += std::string("comments\0string\0", 16);
    bytes += std::string("\xff\xff\xff\x7f", 4); // 2^31 - 1 bytes of comment
    bytes += "just a few bytes";
    std::ofstream(dir + "/big.exr", std::ios::binary) << bytes;
    try {
        readExr(dir + "/big.exr");
        FAIL() << "accepted";
    } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()), dir + "/big.exr: not a readable EXR file: attribute comments states "
                                               "2147483647 bytes, the file holds 16 more");
    }
    // A name longer than OpenEXR reads (31 characters without the long-names flag): it would parse the rest
    // differently from the walk, and a 1 KB file of that kind again took seconds.
    std::string longName("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
    longName += std::string(40, 'n') + std::string("\0string\0\x01\x00\x00\x00x\0", 14);
    std::ofstream(dir + "/long.exr", std::ios::binary) << longName;
    try {
        readExr(dir + "/long.exr");
        FAIL() << "accepted";
    } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()), dir + "/long.exr: not a readable EXR file: an attribute name or type of 40 "
                                               "characters (at most 31)");
    }
    // OpenEXR reads a channel list by its content (up to its empty name), not by the stated size: a list
    // that runs past that size, or ends before it, would make OpenEXR's parse leave the walk (a fuzzing
    // finding: then a string of gigabytes again). So do fixed-size values of another size (box2i: 16 bytes).
    auto withAttribute = [&](const std::string& file, const std::string& nameAndType, uint8_t size,
                             const std::string& value) {
        std::string exr("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
        exr += nameAndType + std::string(1, char(size)) + std::string(3, '\0') + value + std::string(1, '\0');
        std::ofstream(dir + "/" + file, std::ios::binary) << exr;
        try {
            readExr(dir + "/" + file);
            return std::string("accepted");
        } catch (const UserError& e) {
            return std::string(e.what()).substr(dir.size() + 1);
        }
    };
    const std::string channelR = std::string("R\0", 2) + std::string("\x02\0\0\0\0\0\0\0\x01\0\0\0\x01\0\0\0", 16);
    const std::string chlist("channels\0chlist\0", 16);
    EXPECT_EQ(withAttribute("past.exr", chlist, 10, channelR + std::string(1, '\0') + std::string(20, 'x')),
              "past.exr: not a readable EXR file: attribute channels (chlist) states 10 bytes, its content runs "
              "past them");
    EXPECT_EQ(withAttribute("short.exr", chlist, 25, channelR + std::string(7, '\0')),
              "short.exr: not a readable EXR file: attribute channels (chlist) states 25 bytes, its content ends "
              "after 19");
    EXPECT_EQ(withAttribute("box.exr", std::string("dataWindow\0box2i\0", 17), 20, std::string(20, '\0')),
              "box.exr: not a readable EXR file: attribute dataWindow (box2i) states 20 bytes, its content ends "
              "after 16");
    // A data window past the image maxima, refused before OpenEXR sizes its line buffers from it (a
    // 640-byte file 2.5 million pixels wide made it allocate 650 MB: a fuzzing finding).
    std::string window(16, '\0');
    for (const auto& [offset, value] : {std::pair<int, uint32_t>{8, 2555919u}, {12, 15u}})
        for (int b = 0; b < 4; ++b) window[size_t(offset + b)] = char((value >> (8 * b)) & 0xff);
    EXPECT_EQ(withAttribute("wide.exr", std::string("dataWindow\0box2i\0", 17), 16, window),
              "wide.exr: image width is 2555920, more than the maximum 16384 (see the README, file formats)");
    // A data window far from the origin (a fuzzing finding): the frame buffer's origin was computed with
    // pointer arithmetic that overflowed (undefined behaviour, reported by UBSan in scripts/sanitize.sh).
    const std::string farWindow =
        test::repoPath("tests/fuzz/corpus/env_exr/crash-b0199d43aaf541fc82ec985feb815be31ff9b8b9");
    try {
        readExr(farWindow);
    } catch (const UserError&) {
    }
    // Files the program writes still read (the header walk accepts them).
    const std::vector<float> rgba(4 * 4 * 4, 0.5f);
    writeExr(dir + "/ok.exr", 4, 4, {{"", rgba.data()}}, {{"flarelab.note", "x"}});
    EXPECT_EQ(readExr(dir + "/ok.exr").width, 4);
}

} // namespace
} // namespace fl

namespace fl::test {
namespace {

// The final rename failing (here: the output name is a folder; a full disk or a read-only folder fail the
// same call) threw std::filesystem_error, which the program reports as a system failure (exit 4). It is
// the user's to fix: a UserError naming the file, and the temporary file is gone.
TEST(AtomicFile, FailedRenameIsAUserErrorAndLeavesNoTemporary) {
    const std::string dir = makeTempDir("atomic-rename");
    std::filesystem::create_directories(dir + "/frame.png/occupied");
    const std::vector<uint8_t> rgba(2 * 2 * 4, 255);
    try {
        writePng(dir + "/frame.png", 2, 2, rgba);
        FAIL() << "written";
    } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(dir + "/frame.png: cannot write (", 0), 0u) << e.what();
    }
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

} // namespace
} // namespace fl::test
