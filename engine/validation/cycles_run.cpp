#include "validation/cycles_run.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "validation/cycles_export.h"

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <regex>
#include <sys/wait.h>
#include <vector>

namespace fl::validation {

std::string findBlender(const std::string& requested) {
    namespace fs = std::filesystem;
    std::string name = requested;
    if (name.empty()) {
        const char* env = std::getenv("FLARELAB_BLENDER");
        name = env && *env ? env : "blender";
    }
    if (name.find('/') != std::string::npos) {
        if (fs::exists(name))
            return name;
        throwUserError(name, 0, "Blender executable not found");
    }
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "";
    size_t start = 0;
    while (start <= dirs.size()) {
        size_t end = dirs.find(':', start);
        if (end == std::string::npos)
            end = dirs.size();
        fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
        std::error_code ec;
        if (!dirs.empty() && fs::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0)
            return candidate.string();
        start = end + 1;
    }
    throwUserError("'" + name + "' not found on PATH: install Blender 3.4 (Debian: apt-get install blender), "
                   "set FLARELAB_BLENDER or pass --blender PATH");
}

namespace {

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

} // namespace

void runBlender(const std::string& blender, const std::string& scriptPath) {
    // --python-exit-code makes a Python exception a failing exit status.
    const std::string command = shellQuote(blender) + " -b --factory-startup -noaudio --python-exit-code 9 -P " +
                                shellQuote(scriptPath) + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        throwUserError(blender + ": cannot start Blender");
    std::deque<std::string> tail;
    const std::regex sample(R"(\| (?:Scene, )?([^|]+) \| Sample (\d+)/(\d+))");
    char buffer[4096];
    std::string layer;
    while (std::fgets(buffer, sizeof(buffer), pipe)) {
        std::string line(buffer);
        tail.push_back(line);
        if (tail.size() > 30)
            tail.pop_front();
        std::smatch m;
        if (std::regex_search(line, m, sample)) {
            std::fprintf(stderr, "\rcycles: %-24s sample %5s/%-5s", m[1].str().c_str(), m[2].str().c_str(),
                         m[3].str().c_str());
            std::fflush(stderr);
        }
    }
    std::fprintf(stderr, "\n");
    const int status = pclose(pipe);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    if (code != 0) {
        std::string text;
        for (const std::string& l : tail)
            text += "  " + l;
        throwUserError(scriptPath, 0, "Blender failed (exit " + std::to_string(code) + "); its last output:\n" + text);
    }
}

void convertCyclesExr(const std::string& blenderExr, const std::string& outExr, double exposure,
                      const std::map<std::string, std::string>& attributes, const std::string& ambientExr) {
    const ExrImage in = readExr(blenderExr);
    std::vector<std::string> lightLayers;
    bool hasEmissionLayer = false;
    for (const std::string& name : in.layers) {
        const size_t dot = name.find('.');
        if (dot == std::string::npos || name.substr(dot + 1) != "Combined")
            continue;
        const std::string view = name.substr(0, dot);
        if (view == "E")
            hasEmissionLayer = true;
        else
            lightLayers.push_back(view);
    }
    if (lightLayers.empty() && !hasEmissionLayer)
        throwUserError(blenderExr, 0, "no Cycles view layers (L<i>.Combined) in this EXR");
    const size_t count = size_t(in.width) * in.height * 4;
    const double scale = kLumensPerWatt * exposure;
    auto pass = [&](const std::string& view, const std::string& name) -> const std::vector<float>& {
        auto it = in.rgba.find(view + "." + name);
        if (it == in.rgba.end())
            throwUserError(blenderExr, 0, "missing pass " + view + "." + name);
        return it->second;
    };
    // Sum of weight * scale * pass (* colour) over (view, weight) terms.
    using Terms = std::vector<std::pair<std::string, double>>;
    auto combine = [&](const std::string& light, const std::string& color, const Terms& terms) {
        std::vector<float> out(count, 0.0f);
        for (const auto& [view, weight] : terms) {
            const std::vector<float>& l = pass(view, light);
            const std::vector<float>* c = color.empty() ? nullptr : &pass(view, color);
            for (size_t i = 0; i < count; ++i)
                if (i % 4 != 3)
                    out[i] += float(weight * scale * l[i] * (c ? (*c)[i] : 1.0f));
        }
        for (size_t i = 3; i < count; i += 4)
            out[i] = 1.0f;
        return out;
    };
    auto add = [](std::vector<float> a, const std::vector<float>& b) {
        for (size_t i = 0; i < a.size(); ++i)
            if (i % 4 != 3)
                a[i] += b[i];
        return a;
    };
    Terms lights, emissionOnly;
    for (const std::string& v : lightLayers)
        lights.push_back({v, 1.0});
    if (hasEmissionLayer)
        emissionOnly.push_back({"E", 1.0});
    // Light layers: the punctual light's direct and indirect light, and emission seen by the camera (the
    // same in each). E: emission and the light emissive surfaces cast (all of it indirect for flarelab).
    std::vector<float> beauty = combine("Combined", "", lights);
    {
        Terms emitTerms; // remove the repeated camera-visible emission of the light layers
        for (size_t k = 0; k < lightLayers.size(); ++k)
            if (hasEmissionLayer || k > 0)
                emitTerms.push_back({lightLayers[k], -1.0});
        if (!emitTerms.empty())
            beauty = add(beauty, combine("Emit", "", emitTerms));
        if (hasEmissionLayer)
            beauty = add(beauty, combine("Combined", "", emissionOnly));
    }
    std::vector<float> indirectDiffuse = combine("DiffInd", "DiffCol", lights);
    std::vector<float> indirectSpecular = combine("GlossInd", "GlossCol", lights);
    if (hasEmissionLayer) {
        indirectDiffuse = add(add(indirectDiffuse, combine("DiffDir", "DiffCol", emissionOnly)),
                              combine("DiffInd", "DiffCol", emissionOnly));
        indirectSpecular = add(add(indirectSpecular, combine("GlossDir", "GlossCol", emissionOnly)),
                               combine("GlossInd", "GlossCol", emissionOnly));
    }
    const Terms firstView = {{hasEmissionLayer ? std::string("E") : lightLayers.front(), 1.0}};
    std::vector<std::pair<std::string, std::vector<float>>> layers = {
        {"", beauty},
        {"direct_diffuse", combine("DiffDir", "DiffCol", lights)},
        {"direct_specular", combine("GlossDir", "GlossCol", lights)},
        {"indirect_diffuse", indirectDiffuse},
        {"indirect_specular", indirectSpecular},
        {"emission", combine("Emit", "", firstView)},
    };
    if (!ambientExr.empty()) {
        const ExrImage w = readExr(ambientExr);
        if (w.width != in.width || w.height != in.height)
            throwUserError(ambientExr, 0, "size differs from " + blenderExr);
        auto wpass = [&](const std::string& name) -> const std::vector<float>& {
            auto it = w.rgba.find(name);
            if (it == w.rgba.end())
                throwUserError(ambientExr, 0, "missing pass " + name);
            return it->second;
        };
        std::vector<float> amb(count, 1.0f);
        const std::vector<float>&dd = wpass("WD.DiffDir"), &dc = wpass("WD.DiffCol"), &gd = wpass("WS.GlossDir"),
                              &gc = wpass("WS.GlossCol");
        for (size_t i = 0; i < count; ++i)
            if (i % 4 != 3)
                amb[i] = float(scale * (double(dd[i]) * dc[i] + double(gd[i]) * gc[i]));
        layers.push_back({"ambient", std::move(amb)});
    }
    std::vector<ExrLayer> exr;
    for (const auto& [name, pixels] : layers)
        exr.push_back({name, pixels.data()});
    writeExr(outExr, in.width, in.height, exr, attributes, ExrPixelType::Float);
}

} // namespace fl::validation
