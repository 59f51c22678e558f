#pragma once
// Capture scripts (scripts/README.md): a scene, a lens, resolution, frame count and rate, keyframed camera,
// sun and lens parameters with linear or smooth (Catmull-Rom) interpolation, shots with a view and an overlay
// switch, and output names. Loading checks everything and reports "file:line: what" before any frame is
// rendered. No Vulkan here.

#include "core/json_doc.h"

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace fl {

enum class Interpolation { Linear, Smooth };

struct Keyframe {
    double timeS = 0.0;
    std::vector<double> values;
    int line = 0;
};

// A keyframed vector of channels. Smooth: piecewise cubic Hermite with Catmull-Rom tangents
// (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]) (one-sided at the ends): passes through every key, C1 in time.
struct Track {
    Interpolation interpolation = Interpolation::Smooth;
    std::vector<Keyframe> keys;
    bool empty() const { return keys.empty(); }
    std::vector<double> evaluate(double timeS) const;
};

struct Shot {
    int firstFrame = 0, lastFrame = 0; // inclusive
    std::string view = "beauty";
    bool overlay = false;
};

struct CaptureScript {
    std::string path;
    std::string scenePath;        // resolved against the script's folder
    std::string lensPath;         // "" : no lens flare
    int lensConfig = 1;
    std::string lensCoatings;     // auto | none | single | multi (optics/coating.h); "": the command line's
    int width = 1280, height = 720;
    int frameCount = 1;
    double fps = 24.0;
    std::optional<double> ev100;
    std::optional<int> gltfCamera; // use the scene's camera N instead of the camera track
    std::string outputPattern = "frame_%04d";
    bool writePng = true, writeExr = true;
    std::vector<std::string> layers = {"beauty"};
    Track camera;                 // position xyz, target xyz, vertical fov in degrees
    Track sun;                    // azimuth, elevation in degrees
    Track lens;                   // f-number, blade count, coating thickness offset (nm)
    std::vector<Shot> shots;
};

struct ScriptFrame {
    int index = 0;
    double timeS = 0.0;
    std::optional<glm::dvec3> cameraPosition, cameraTarget;
    std::optional<double> cameraFovDeg;
    std::optional<glm::dvec3> directionToSun; // world, unit
    std::optional<double> fNumber, coatingOffsetNm;
    std::optional<int> blades;
    std::string view = "beauty";
    bool overlay = false;
    std::string outputStem;     // e.g. frame_0007
};

// The views a script may name (the flare's views included).
bool isKnownView(const std::string& view);

CaptureScript loadCaptureScript(const std::string& path);
CaptureScript parseCaptureScript(const JsonValue& root, const std::string& path);
ScriptFrame evaluateFrame(const CaptureScript& script, int frame);

// Azimuth 0 looks along -Z, positive toward +X; elevation above the horizon (+Y up).
glm::dvec3 directionFromAzimuthElevation(double azimuthDeg, double elevationDeg);

} // namespace fl
