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
                      const std::map<std::string, std::string>& attributes) {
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
    // sum over light layers of f(layer), minus (n - 1) f(E) (or f(E) alone without lights).
    auto combine = [&](const std::string& light, const std::string& color) {
        std::vector<float> out(count, 0.0f);
        auto add = [&](const std::string& view, double weight) {
            const std::vector<float>& l = pass(view, light);
            const std::vector<float>* c = color.empty() ? nullptr : &pass(view, color);
            for (size_t i = 0; i < count; ++i)
                if (i % 4 != 3)
                    out[i] += float(weight * scale * l[i] * (c ? (*c)[i] : 1.0f));
        };
        for (const std::string& v : lightLayers)
            add(v, 1.0);
        if (hasEmissionLayer)
            add("E", lightLayers.empty() ? 1.0 : 1.0 - double(lightLayers.size()));
        for (size_t i = 3; i < count; i += 4)
            out[i] = 1.0f;
        return out;
    };
    const std::vector<std::pair<std::string, std::vector<float>>> layers = {
        {"", combine("Combined", "")},
        {"direct_diffuse", combine("DiffDir", "DiffCol")},
        {"direct_specular", combine("GlossDir", "GlossCol")},
        {"indirect_diffuse", combine("DiffInd", "DiffCol")},
        {"indirect_specular", combine("GlossInd", "GlossCol")},
        {"emission", hasEmissionLayer ? [&] {
             std::vector<float> e(count);
             const std::vector<float>& src = pass("E", "Emit");
             for (size_t i = 0; i < count; ++i)
                 e[i] = i % 4 == 3 ? 1.0f : float(scale * src[i]);
             return e;
         }() : combine("Emit", "")},
    };
    std::vector<ExrLayer> exr;
    for (const auto& [name, pixels] : layers)
        exr.push_back({name, pixels.data()});
    writeExr(outExr, in.width, in.height, exr, attributes, ExrPixelType::Float);
}

} // namespace fl::validation
