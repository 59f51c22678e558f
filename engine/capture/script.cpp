#include "capture/script.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace fl {
namespace {

struct Ctx {
    std::string path;
    [[noreturn]] void fail(int line, const std::string& what) const { throwUserError(path, line, what); }
};

void checkKeys(const Ctx& c, const JsonValue& obj, const std::set<std::string>& allowed, const std::string& where) {
    for (size_t i = 0; i < obj.members.size(); ++i)
        if (!allowed.count(obj.members[i].first)) {
            std::string list;
            for (const std::string& a : allowed)
                list += (list.empty() ? "" : ", ") + a;
            c.fail(obj.memberLines[i], where + ": unknown key \"" + obj.members[i].first + "\" (allowed: " + list + ")");
        }
}

const JsonValue& expect(const Ctx& c, const JsonValue& v, JsonValue::Type type, const std::string& what) {
    if (v.type != type)
        c.fail(v.line, what + " must be " + JsonValue::typeName(type) + ", not " + JsonValue::typeName(v.type));
    return v;
}

double number(const Ctx& c, const JsonValue& v, const std::string& what, double lo, double hi) {
    expect(c, v, JsonValue::Type::Number, what);
    if (!(v.number >= lo && v.number <= hi))
        c.fail(v.line, what + " = " + std::to_string(v.number) + " is outside [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
    return v.number;
}

int integer(const Ctx& c, const JsonValue& v, const std::string& what, int lo, int hi) {
    double x = number(c, v, what, lo, hi);
    if (x != std::floor(x))
        c.fail(v.line, what + " must be a whole number");
    return int(x);
}

std::string resolveFile(const Ctx& c, const JsonValue& v, const std::string& what) {
    expect(c, v, JsonValue::Type::String, what);
    std::filesystem::path p(v.string);
    if (p.is_relative())
        p = std::filesystem::path(c.path).parent_path() / p;
    // The error_code form: a name too long for the system (or otherwise unusable) is a mistake in the
    // script, not a std::filesystem_error out of the reader (a fuzzing finding).
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec))
        c.fail(v.line, what + ": no such file: " + p.string() + (ec ? " (" + ec.message() + ")" : ""));
    return p.string();
}

struct Channel {
    const char* key;
    int size;        // 1: a number, 3: an array of three numbers
    double lo, hi;
};

Track parseTrack(const Ctx& c, const JsonValue& v, const std::string& name, const std::vector<Channel>& channels) {
    expect(c, v, JsonValue::Type::Object, name);
    checkKeys(c, v, {"interpolation", "keys"}, name);
    Track track;
    if (const JsonValue* interp = v.find("interpolation")) {
        expect(c, *interp, JsonValue::Type::String, name + ".interpolation");
        if (interp->string == "linear")
            track.interpolation = Interpolation::Linear;
        else if (interp->string == "smooth")
            track.interpolation = Interpolation::Smooth;
        else
            c.fail(interp->line, name + ".interpolation must be \"linear\" or \"smooth\", not \"" + interp->string + "\"");
    }
    const JsonValue* keys = v.find("keys");
    if (!keys)
        c.fail(v.line, name + ": \"keys\" is missing");
    expect(c, *keys, JsonValue::Type::Array, name + ".keys");
    if (keys->items.empty())
        c.fail(keys->line, name + ".keys is empty");
    std::set<std::string> allowed = {"time"};
    for (const Channel& ch : channels)
        allowed.insert(ch.key);
    for (size_t k = 0; k < keys->items.size(); ++k) {
        const JsonValue& key = keys->items[k];
        std::string where = name + ".keys[" + std::to_string(k) + "]";
        expect(c, key, JsonValue::Type::Object, where);
        checkKeys(c, key, allowed, where);
        Keyframe frame;
        frame.line = key.line;
        const JsonValue* time = key.find("time");
        if (!time)
            c.fail(key.line, where + ": \"time\" (seconds) is missing");
        frame.timeS = number(c, *time, where + ".time", 0.0, 1e6);
        if (!track.keys.empty() && frame.timeS <= track.keys.back().timeS)
            c.fail(time->line, where + ".time = " + std::to_string(frame.timeS) +
                                   ": keyframes must be in increasing time order (previous key at " +
                                   std::to_string(track.keys.back().timeS) + ")");
        for (const Channel& ch : channels) {
            const JsonValue* value = key.find(ch.key);
            std::string what = where + "." + ch.key;
            if (!value)
                c.fail(key.line, where + ": \"" + ch.key + "\" is missing (every key of " + name + " needs it)");
            if (ch.size == 1) {
                frame.values.push_back(number(c, *value, what, ch.lo, ch.hi));
            } else {
                expect(c, *value, JsonValue::Type::Array, what);
                if (int(value->items.size()) != ch.size)
                    c.fail(value->line, what + " must hold " + std::to_string(ch.size) + " numbers");
                for (const JsonValue& item : value->items)
                    frame.values.push_back(number(c, item, what, ch.lo, ch.hi));
            }
        }
        track.keys.push_back(frame);
    }
    return track;
}

} // namespace

std::vector<double> Track::evaluate(double t) const {
    if (keys.empty())
        return {};
    if (t <= keys.front().timeS)
        return keys.front().values;
    if (t >= keys.back().timeS)
        return keys.back().values;
    size_t i = 0;
    while (i + 1 < keys.size() && keys[i + 1].timeS <= t)
        ++i;
    const Keyframe& a = keys[i];
    const Keyframe& b = keys[i + 1];
    double h = b.timeS - a.timeS;
    double s = (t - a.timeS) / h;
    std::vector<double> out(a.values.size());
    for (size_t c = 0; c < out.size(); ++c) {
        if (interpolation == Interpolation::Linear) {
            out[c] = a.values[c] + s * (b.values[c] - a.values[c]);
            continue;
        }
        // Catmull-Rom tangents (units per second) for non-uniform key times.
        auto tangent = [&](size_t k) {
            size_t lo = k == 0 ? 0 : k - 1, hi = std::min(k + 1, keys.size() - 1);
            return (keys[hi].values[c] - keys[lo].values[c]) / (keys[hi].timeS - keys[lo].timeS);
        };
        double m0 = tangent(i) * h, m1 = tangent(i + 1) * h;
        double s2 = s * s, s3 = s2 * s;
        out[c] = (2 * s3 - 3 * s2 + 1) * a.values[c] + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * b.values[c] +
                 (s3 - s2) * m1;
    }
    return out;
}

bool isKnownView(const std::string& view) {
    static const std::set<std::string> views = {"beauty", "scene", "flare", "reldist", "area", "aperture", "grid"};
    if (views.count(view))
        return true;
    int a = 0, b = 0;
    char tail = 0;
    return std::sscanf(view.c_str(), "ghost:%d,%d%c", &a, &b, &tail) == 2;
}

glm::dvec3 directionFromAzimuthElevation(double azimuthDeg, double elevationDeg) {
    double az = azimuthDeg * M_PI / 180.0, el = elevationDeg * M_PI / 180.0;
    return {std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el)};
}

CaptureScript parseCaptureScript(const JsonValue& root, const std::string& path) {
    Ctx c{path};
    CaptureScript s;
    s.path = path;
    expect(c, root, JsonValue::Type::Object, "the script");
    checkKeys(c, root, {"scene", "lens", "lens_config", "lens_coatings", "width", "height", "frames", "fps", "ev100", "gltf_camera",
                        "output", "camera", "sun", "lens_keys", "shots", "comment"},
              "the script");
    const JsonValue* scene = root.find("scene");
    if (!scene)
        c.fail(root.line, "\"scene\" (a .gltf or .glb file) is missing");
    s.scenePath = resolveFile(c, *scene, "scene");
    if (const JsonValue* v = root.find("lens"))
        s.lensPath = resolveFile(c, *v, "lens");
    if (const JsonValue* v = root.find("lens_config"))
        s.lensConfig = integer(c, *v, "lens_config", 1, 1000);
    if (const JsonValue* v = root.find("lens_coatings")) {
        expect(c, *v, JsonValue::Type::String, "lens_coatings");
        if (v->string != "auto" && v->string != "none" && v->string != "single" && v->string != "multi")
            c.fail(v->line, "lens_coatings: \"" + v->string + "\" is not one of auto, none, single, multi");
        s.lensCoatings = v->string;
    }
    if (const JsonValue* v = root.find("width"))
        s.width = integer(c, *v, "width", 16, 16384);
    if (const JsonValue* v = root.find("height"))
        s.height = integer(c, *v, "height", 16, 16384);
    if (const JsonValue* v = root.find("frames"))
        s.frameCount = integer(c, *v, "frames", 1, 1000000);
    if (const JsonValue* v = root.find("fps"))
        s.fps = number(c, *v, "fps", 0.001, 1000.0);
    if (const JsonValue* v = root.find("ev100"))
        s.ev100 = number(c, *v, "ev100", -10.0, 30.0);
    if (const JsonValue* v = root.find("gltf_camera"))
        s.gltfCamera = integer(c, *v, "gltf_camera", 0, 1 << 20);
    if (const JsonValue* out = root.find("output")) {
        expect(c, *out, JsonValue::Type::Object, "output");
        checkKeys(c, *out, {"name", "png", "exr", "layers"}, "output");
        if (const JsonValue* v = out->find("name")) {
            expect(c, *v, JsonValue::Type::String, "output.name");
            size_t percents = std::count(v->string.begin(), v->string.end(), '%');
            if (v->string.find("%04d") == std::string::npos || percents != 1 ||
                v->string.find('/') != std::string::npos || v->string.size() > 200)
                c.fail(v->line, "output.name must contain %04d (the frame number) once, no other '%' and no '/'");
            s.outputPattern = v->string;
        }
        if (const JsonValue* v = out->find("png"))
            s.writePng = expect(c, *v, JsonValue::Type::Bool, "output.png").boolean;
        if (const JsonValue* v = out->find("exr"))
            s.writeExr = expect(c, *v, JsonValue::Type::Bool, "output.exr").boolean;
        if (const JsonValue* v = out->find("layers")) {
            expect(c, *v, JsonValue::Type::Array, "output.layers");
            s.layers.clear();
            for (const JsonValue& l : v->items) {
                expect(c, l, JsonValue::Type::String, "output.layers[]");
                if (!isKnownView(l.string))
                    c.fail(l.line, "output.layers: unknown layer \"" + l.string + "\"");
                s.layers.push_back(l.string);
            }
        }
        if (!s.writePng && !s.writeExr)
            c.fail(out->line, "output: png and exr are both off: nothing would be written");
    }
    if (const JsonValue* v = root.find("camera"))
        s.camera = parseTrack(c, *v, "camera", {{"position", 3, -1e6, 1e6}, {"target", 3, -1e6, 1e6},
                                                {"fov_deg", 1, 1.0, 170.0}});
    if (s.gltfCamera && !s.camera.empty())
        c.fail(root.find("camera")->line, "camera: give either gltf_camera or a camera track, not both");
    if (const JsonValue* v = root.find("sun"))
        s.sun = parseTrack(c, *v, "sun", {{"azimuth_deg", 1, -720.0, 720.0}, {"elevation_deg", 1, -90.0, 90.0}});
    if (const JsonValue* v = root.find("lens_keys")) {
        if (s.lensPath.empty())
            c.fail(v->line, "lens_keys: the script names no lens");
        s.lens = parseTrack(c, *v, "lens_keys", {{"f_number", 1, 0.5, 64.0}, {"blades", 1, 3.0, 32.0},
                                                 {"coating_offset_nm", 1, -500.0, 500.0}});
    }
    if (const JsonValue* v = root.find("shots")) {
        expect(c, *v, JsonValue::Type::Array, "shots");
        int next = 0;
        for (size_t i = 0; i < v->items.size(); ++i) {
            const JsonValue& shot = v->items[i];
            std::string where = "shots[" + std::to_string(i) + "]";
            expect(c, shot, JsonValue::Type::Object, where);
            checkKeys(c, shot, {"from", "to", "view", "overlay"}, where);
            Shot sh;
            const JsonValue* from = shot.find("from");
            const JsonValue* to = shot.find("to");
            if (!from || !to)
                c.fail(shot.line, where + ": \"from\" and \"to\" (frame numbers) are required");
            sh.firstFrame = integer(c, *from, where + ".from", 0, s.frameCount - 1);
            sh.lastFrame = integer(c, *to, where + ".to", sh.firstFrame, s.frameCount - 1);
            if (sh.firstFrame < next)
                c.fail(from->line, where + ".from = " + std::to_string(sh.firstFrame) + " overlaps the previous shot");
            next = sh.lastFrame + 1;
            if (const JsonValue* view = shot.find("view")) {
                expect(c, *view, JsonValue::Type::String, where + ".view");
                if (!isKnownView(view->string))
                    c.fail(view->line, where + ".view: unknown view \"" + view->string + "\"");
                sh.view = view->string;
            }
            if (const JsonValue* overlay = shot.find("overlay"))
                sh.overlay = expect(c, *overlay, JsonValue::Type::Bool, where + ".overlay").boolean;
            s.shots.push_back(sh);
        }
    }
    return s;
}

CaptureScript loadCaptureScript(const std::string& path) { return parseCaptureScript(readJsonFile(path), path); }

ScriptFrame evaluateFrame(const CaptureScript& s, int frame) {
    ScriptFrame f;
    f.index = frame;
    f.timeS = frame / s.fps; // fixed time step: frame i is at i / fps
    if (!s.camera.empty()) {
        std::vector<double> v = s.camera.evaluate(f.timeS);
        f.cameraPosition = glm::dvec3(v[0], v[1], v[2]);
        f.cameraTarget = glm::dvec3(v[3], v[4], v[5]);
        f.cameraFovDeg = v[6];
    }
    if (!s.sun.empty()) {
        std::vector<double> v = s.sun.evaluate(f.timeS);
        f.directionToSun = directionFromAzimuthElevation(v[0], v[1]);
    }
    if (!s.lens.empty()) {
        std::vector<double> v = s.lens.evaluate(f.timeS);
        f.fNumber = v[0];
        f.blades = int(std::lround(v[1]));
        f.coatingOffsetNm = v[2];
    }
    for (const Shot& sh : s.shots)
        if (frame >= sh.firstFrame && frame <= sh.lastFrame) {
            f.view = sh.view;
            f.overlay = sh.overlay;
        }
    char name[512];
    std::snprintf(name, sizeof(name), s.outputPattern.c_str(), frame);
    f.outputStem = name;
    return f;
}

} // namespace fl
