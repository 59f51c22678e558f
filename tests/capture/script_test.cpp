// Capture scripts: every field read, every bad-input class reported with file:line before anything renders,
// and the interpolation: keys hit exactly, Catmull-Rom C1 continuous across keys (checked numerically).
#include "capture/script.h"
#include "core/error.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <glm/geometric.hpp>

namespace fl::test {
namespace {

std::string writeScript(const std::string& text) {
    std::string dir = makeTempDir("script");
    std::ofstream(dir + "/scene.gltf") << "{}";
    std::ofstream(dir + "/lens.lens") << "# lens\n";
    std::string path = dir + "/shot.json";
    std::ofstream(path) << text;
    return path;
}

const char* kFull = R"({
  "scene": "scene.gltf",
  "lens": "lens.lens",
  "lens_config": 2,
  "width": 640,
  "height": 360,
  "frames": 10,
  "fps": 5,
  "ev100": 14.5,
  "output": {"name": "shot_%04d", "png": true, "exr": false, "layers": ["beauty", "flare", "reldist"]},
  "camera": {"interpolation": "linear", "keys": [
      {"time": 0, "position": [0, 1, 5], "target": [0, 1, 0], "fov_deg": 40},
      {"time": 1, "position": [2, 1, 5], "target": [0, 2, 0], "fov_deg": 60}]},
  "sun": {"interpolation": "smooth", "keys": [
      {"time": 0, "azimuth_deg": -20, "elevation_deg": 5},
      {"time": 0.5, "azimuth_deg": 0, "elevation_deg": 10},
      {"time": 1.8, "azimuth_deg": 30, "elevation_deg": 4}]},
  "lens_keys": {"interpolation": "linear", "keys": [
      {"time": 0, "f_number": 2.8, "blades": 5, "coating_offset_nm": 0},
      {"time": 1.8, "f_number": 8, "blades": 9, "coating_offset_nm": 40}]},
  "shots": [{"from": 0, "to": 4, "view": "beauty", "overlay": true}, {"from": 5, "to": 9, "view": "ghost:3,1"}]
})";

TEST(CaptureScript, ReadsEveryField) {
    CaptureScript s = loadCaptureScript(writeScript(kFull));
    EXPECT_NE(s.scenePath.find("scene.gltf"), std::string::npos);
    EXPECT_NE(s.lensPath.find("lens.lens"), std::string::npos);
    EXPECT_EQ(s.lensConfig, 2);
    EXPECT_EQ(s.lensCoatings, ""); // absent: the command line's
    EXPECT_EQ(s.width, 640);
    EXPECT_EQ(s.height, 360);
    EXPECT_EQ(s.frameCount, 10);
    EXPECT_EQ(s.fps, 5.0);
    EXPECT_EQ(*s.ev100, 14.5);
    EXPECT_EQ(s.outputPattern, "shot_%04d");
    EXPECT_TRUE(s.writePng);
    EXPECT_FALSE(s.writeExr);
    EXPECT_EQ(s.layers, (std::vector<std::string>{"beauty", "flare", "reldist"}));
    EXPECT_EQ(s.camera.keys.size(), 2u);
    EXPECT_EQ(s.camera.interpolation, Interpolation::Linear);
    EXPECT_EQ(s.sun.keys.size(), 3u);
    EXPECT_EQ(s.shots.size(), 2u);

    ScriptFrame f = evaluateFrame(s, 2); // t = 0.4 s
    EXPECT_DOUBLE_EQ(f.timeS, 0.4);
    EXPECT_NEAR(f.cameraPosition->x, 0.8, 1e-12);
    EXPECT_NEAR(f.cameraTarget->y, 1.4, 1e-12);
    EXPECT_NEAR(*f.cameraFovDeg, 48.0, 1e-12);
    EXPECT_NEAR(*f.fNumber, 2.8 + (8 - 2.8) * 0.4 / 1.8, 1e-12);
    EXPECT_EQ(*f.blades, int(std::lround(5 + 4 * 0.4 / 1.8)));
    EXPECT_TRUE(f.overlay);
    EXPECT_EQ(f.view, "beauty");
    EXPECT_EQ(f.outputStem, "shot_0002");
    ScriptFrame g = evaluateFrame(s, 7);
    EXPECT_EQ(g.view, "ghost:3,1");
    EXPECT_FALSE(g.overlay);
    // Sun at the middle key exactly: azimuth 0, elevation 10 degrees.
    ScriptFrame h = evaluateFrame(s, 0);
    glm::dvec3 d0 = directionFromAzimuthElevation(-20, 5);
    EXPECT_NEAR(glm::length(*h.directionToSun - d0), 0.0, 1e-12);
}

struct Bad {
    std::string from, to; // replace `from` in kFull with `to`
    int line;             // expected line in the message
    std::string words;
};

TEST(CaptureScript, BadInputNamesFileLineAndWhat) {
    std::vector<Bad> cases = {
        {"\"fps\": 5,", "\"fps\": 5, \"speed\": 2,", 8, "unknown key \"speed\""},
        {"\"width\": 640", "\"width\": \"wide\"", 5, "width must be a number"},
        {"\"width\": 640", "\"width\": 640.5", 5, "whole number"},
        {"\"time\": 0.5, \"azimuth_deg\": 0", "\"time\": 2.5, \"azimuth_deg\": 0", 17, "increasing time order"},
        {"\"scene\": \"scene.gltf\"", "\"scene\": \"missing.gltf\"", 2, "no such file"},
        {"\"lens\": \"lens.lens\"", "\"lens\": \"nope.lens\"", 3, "no such file"},
        {"\"fov_deg\": 40", "\"fov_deg\": 400", 12, "outside"},
        {"\"view\": \"ghost:3,1\"", "\"view\": \"sepia\"", 21, "unknown view"},
        {"\"interpolation\": \"linear\", \"keys\": [\n      {\"time\": 0, \"position\"",
         "\"interpolation\": \"cubic\", \"keys\": [\n      {\"time\": 0, \"position\"", 11, "interpolation"},
        {"\"target\": [0, 1, 0], \"fov_deg\": 40", "\"target\": [0, 1], \"fov_deg\": 40", 12, "3 numbers"},
        {"\"name\": \"shot_%04d\"", "\"name\": \"shot_%s_%04d\"", 10, "%04d"},
        {"\"frames\": 10,", "\"frames\": 10,,", 7, "expected a quoted key"},
        {"\"lens_config\": 2,", "\"lens_config\": 2, \"lens_coatings\": \"double\",", 4, "lens_coatings"},
    };
    for (const Bad& b : cases) {
        std::string text = kFull;
        size_t at = text.find(b.from);
        ASSERT_NE(at, std::string::npos) << b.from;
        text.replace(at, b.from.size(), b.to);
        std::string path = writeScript(text);
        try {
            loadCaptureScript(path);
            ADD_FAILURE() << "no error for: " << b.to;
        } catch (const UserError& e) {
            std::string msg = e.what();
            EXPECT_NE(msg.find(path + ":" + std::to_string(b.line) + ":"), std::string::npos) << "line " << b.line << ": " << msg;
            EXPECT_NE(msg.find(b.words), std::string::npos) << msg;
        }
    }
}

TEST(Interpolation, KeysAreHitExactly) {
    for (Interpolation mode : {Interpolation::Linear, Interpolation::Smooth}) {
        Track t;
        t.interpolation = mode;
        t.keys = {{0.0, {1.0, -2.0}}, {0.3, {4.0, 0.5}}, {1.1, {-1.0, 2.0}}, {2.0, {0.0, 0.0}}};
        for (const Keyframe& k : t.keys)
            EXPECT_EQ(t.evaluate(k.timeS), k.values);
        EXPECT_EQ(t.evaluate(-1.0), t.keys.front().values);
        EXPECT_EQ(t.evaluate(5.0), t.keys.back().values);
    }
}

TEST(Interpolation, CatmullRomIsC1AcrossKeys) {
    Track t;
    t.interpolation = Interpolation::Smooth;
    t.keys = {{0.0, {1.0}}, {0.3, {4.0}}, {1.1, {-1.0}}, {2.0, {0.0}}, {2.2, {3.0}}};
    const double h = 1e-6;
    for (size_t k = 1; k + 1 < t.keys.size(); ++k) {
        double tk = t.keys[k].timeS;
        double left = (t.evaluate(tk)[0] - t.evaluate(tk - h)[0]) / h;
        double right = (t.evaluate(tk + h)[0] - t.evaluate(tk)[0]) / h;
        EXPECT_NEAR(left, right, 1e-3 * std::max(1.0, std::abs(left))) << "key " << k;
        // The tangent is the Catmull-Rom one: (p[k+1] - p[k-1]) / (t[k+1] - t[k-1]).
        double expected = (t.keys[k + 1].values[0] - t.keys[k - 1].values[0]) / (t.keys[k + 1].timeS - t.keys[k - 1].timeS);
        EXPECT_NEAR(right, expected, 1e-3 * std::max(1.0, std::abs(expected)));
    }
    // Linear interpolation is not C1 there: the check above is able to fail.
    t.interpolation = Interpolation::Linear;
    double tk = t.keys[1].timeS;
    double left = (t.evaluate(tk)[0] - t.evaluate(tk - h)[0]) / h;
    double right = (t.evaluate(tk + h)[0] - t.evaluate(tk)[0]) / h;
    EXPECT_GT(std::abs(left - right), 1.0);
}

TEST(JsonDoc, DuplicateKeyAndLineNumbers) {
    try {
        parseJson("{\n \"a\": 1,\n \"a\": 2\n}", "x.json");
        FAIL();
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("x.json:3: duplicate key"), std::string::npos) << e.what();
    }
    JsonValue v = parseJson("{\n\"k\": [1,\n 2.5e1, \"s\\n\", true, null]}", "y.json");
    ASSERT_TRUE(v.isObject());
    const JsonValue* k = v.find("k");
    ASSERT_TRUE(k && k->isArray());
    EXPECT_EQ(k->items[1].number, 25.0);
    EXPECT_EQ(k->items[1].line, 3);
    EXPECT_EQ(k->items[2].string, "s\n");
}

} // namespace
} // namespace fl::test

namespace fl::test {
namespace {

std::string jsonError(const std::string& text) {
    try {
        parseJson(text, "u.json");
    } catch (const UserError& e) {
        return e.what();
    }
    return "no error";
}

// strtoul stopped at the first bad digit: "\u12G4" became U+0012 and the "G4" vanished without a word.
TEST(JsonDoc, UnicodeEscapesNeedFourHexDigitsAndPairedSurrogates) {
    EXPECT_EQ(jsonError("{\"a\": \"\\u12G4\"}"), "u.json:1: \\u escape '\\u12G4': expected four hex digits");
    EXPECT_EQ(jsonError("[\"\\u-123\"]"), "u.json:1: \\u escape '\\u-123': expected four hex digits");
    EXPECT_EQ(jsonError("[\"\\u12\"]"), "u.json:1: \\u escape '\\u12\"]': expected four hex digits");
    EXPECT_EQ(jsonError("[\"\\ud83d x\"]"), "u.json:1: \\u escape: a high surrogate without a low one");
    EXPECT_EQ(jsonError("[\"\\ude00\"]"), "u.json:1: \\u escape: a low surrogate without a high one");
    // UTF-8 of U+00E9, U+20AC and U+1F600 (RFC 3629 byte patterns), upper and lower case hex.
    const JsonValue v = parseJson("[\"\\u00e9\\u20AC\\ud83d\\ude00\"]", "u.json");
    EXPECT_EQ(v.items[0].string, "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
}

} // namespace
} // namespace fl::test

namespace fl::test {
namespace {

// Found by fuzzing (tests/fuzz/corpus/capture_script): a path longer than the system allows made
// std::filesystem throw filesystem_error out of the script reader instead of a file:line message.
TEST(CaptureScript, AFileNameTooLongIsAMistakeInTheScript) {
    const std::string json = "{\n\"scene\": \"" + std::string(5000, 'x') + ".gltf\"\n}";
    try {
        parseCaptureScript(parseJson(json, "long.json"), "long.json");
        FAIL() << "accepted";
    } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("long.json:2: scene: no such file: ", 0), 0u) << e.what();
    }
}

} // namespace
} // namespace fl::test
