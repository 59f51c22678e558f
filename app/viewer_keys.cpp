// The viewer's keys: one switch from key to change, and the help panel that lists them all.
#include "viewer_state.h"
#include "viewer_camera.h"

#include "core/error.h"
#include "core/text_file.h"
#include "optics/paraxial.h"
#include "scene/exposure.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace fl::app {

const std::vector<std::string>& viewerHelpLines() {
    static const std::vector<std::string> lines = {
        "H / F1      this help",
        "O           overlay on/off",
        "C           lens cross-section on/off",
        "V           next debug view",
        "N / ]       next ghost by energy, alone",
        "Shift+N / [ previous ghost",
        "Enter       selected ghost alone / with all",
        "B           all ghosts (no selection)",
        "arrows      move the sun (Shift: 5 deg)",
        "Shift+drag  drag the sun (or middle drag)",
        "left drag   orbit the camera",
        "right drag  look around (fly)",
        "W A S D     fly (Q/E: down/up, Shift: x5)",
        "F / Shift+F f-number: one stop up/down",
        "K / Shift+K aperture blades",
        "U / Shift+U blade curvature +-0.05",
        "I / Shift+I coating offset +-10 nm",
        "Y           coatings auto/none/single/multi",
        "G / Shift+G ray grid (adaptive, 8..128)",
        "Z / Shift+Z wavelengths (auto, 1..16)",
        "X / Shift+X culling threshold x10 / /10",
        "M           reference: off/side/wipe/diff",
        ", / .       move the wipe (Ctrl+mouse)",
        "+ / -       exposure +-0.5 EV",
        "T           next tone mapper",
        "L / Shift+L next / previous lens of --lens-dir",
        "R           reload shaders",
        "P           screenshot (PNG)",
        "Esc         quit",
    };
    return lines;
}

std::pair<int, int> keyFromName(const std::string& text) {
    std::string name = text;
    int mods = 0;
    if (name.rfind("Shift+", 0) == 0 && name.size() > 6) {
        mods = GLFW_MOD_SHIFT;
        name = name.substr(6);
    }
    if (name == "Wait" && mods == 0)
        return {kWaitKey, 0};
    if (name.size() == 1 && name[0] >= 'A' && name[0] <= 'Z')
        return {GLFW_KEY_A + (name[0] - 'A'), mods};
    static const std::map<std::string, int> names = {
        {"Left", GLFW_KEY_LEFT},   {"Right", GLFW_KEY_RIGHT},     {"Up", GLFW_KEY_UP},
        {"Down", GLFW_KEY_DOWN},   {"Plus", GLFW_KEY_EQUAL},      {"Minus", GLFW_KEY_MINUS},
        {"F1", GLFW_KEY_F1},       {"Escape", GLFW_KEY_ESCAPE},   {"Enter", GLFW_KEY_ENTER},
        {"[", GLFW_KEY_LEFT_BRACKET}, {"]", GLFW_KEY_RIGHT_BRACKET}, {"Comma", GLFW_KEY_COMMA},
        {"Period", GLFW_KEY_PERIOD}};
    auto it = names.find(name);
    if (it == names.end())
        throwUserError("--keys: unknown key '" + text + "' (A..Z, Shift+A.., Left Right Up Down Plus Minus F1 "
                       "Escape Enter [ ] Comma Period, or Wait)");
    return {it->second, mods};
}

void setSunDirection(glm::vec3 directionToSunWorld, render::FrameSettings& settings, render::LoadedScene& scene) {
    settings.sun.directionToSunWorld = glm::normalize(directionToSunWorld);
    if (scene.gpu && settings.sunLight >= 0)
        scene.gpu->lights[size_t(settings.sunLight)].directionWorld = -settings.sun.directionToSunWorld;
}

namespace {

// The next value of `list` after (or before) `current` (the nearest entry when it is not in the list).
template <typename T>
T cycle(const std::vector<T>& list, T current, bool back) {
    size_t i = 0;
    while (i < list.size() && list[i] < current)
        ++i;
    const bool exact = i < list.size() && list[i] == current;
    if (back)
        return i == 0 ? list.back() : list[i - 1];
    const size_t next = exact ? i + 1 : i;
    return next >= list.size() ? list.front() : list[next];
}

void turnSun(int key, int mods, render::FrameSettings& settings, render::LoadedScene& scene) {
    // Turn the sun about the camera's up or right axis by 1 degree (5 with Shift).
    const double step = glm::radians((mods & GLFW_MOD_SHIFT) ? 5.0 : 1.0);
    glm::dvec3 forward = glm::normalize(glm::dvec3(settings.camera.targetWorld - settings.camera.positionWorld));
    glm::dvec3 up(settings.camera.upWorld);
    glm::dvec3 right = glm::normalize(glm::cross(forward, up));
    glm::dvec3 axis = (key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT) ? glm::cross(right, forward) : right;
    double angle = (key == GLFW_KEY_LEFT || key == GLFW_KEY_DOWN) ? step : -step;
    if (key == GLFW_KEY_UP || key == GLFW_KEY_DOWN)
        angle = -angle;
    glm::dvec3 d(settings.sun.directionToSunWorld);
    d = d * std::cos(angle) + glm::cross(axis, d) * std::sin(angle) + axis * glm::dot(axis, d) * (1 - std::cos(angle));
    setSunDirection(glm::vec3(d), settings, scene);
}

// The flare's ghost selection into its solo index and view.
void applySelection(const ViewState& st, FlareHook& flare, render::Session& session) {
    flare.solo = -1;
    if (st.browser.selected && st.browser.isolate) {
        const auto& list = flare.renderer.upload().ghostList;
        auto it = std::find(list.begin(), list.end(), *st.browser.selected);
        if (it != list.end())
            flare.solo = int(it - list.begin());
    }
    if (flare.solo >= 0)
        flare.view = flare::FlareView::Ghost;
    else if (flare.view == flare::FlareView::Ghost)
        flare.view = flare::FlareView::Beauty;
    flare.attach(session);
}

// A flare option key: edits the options and asks for the flare to be set up again.
bool flareOptionKey(int key, bool shift, ViewState& st, const FlareHook& flare, FlareOptions& f) {
    char text[128] = "";
    switch (key) {
    case GLFW_KEY_F: {
        const double current = flare.enabled ? optics::analyseParaxial(flare.renderer.lens()).fNumber : 8.0;
        f.fNumber = current * (shift ? 1.0 / std::sqrt(2.0) : std::sqrt(2.0));
        std::snprintf(text, sizeof(text), "f-number %.2f", f.fNumber);
        break;
    }
    case GLFW_KEY_K:
        f.apertureBlades = cycle<int>({0, 5, 6, 7, 8, 9, 10, 12, 16}, f.apertureBlades, shift);
        std::snprintf(text, sizeof(text), "aperture blades %d%s", f.apertureBlades, f.apertureBlades ? "" : " (circular)");
        break;
    case GLFW_KEY_U:
        f.apertureCurvature = std::clamp(f.apertureCurvature + (shift ? -0.05 : 0.05), -0.5, 0.5);
        std::snprintf(text, sizeof(text), "blade curvature %.2f", f.apertureCurvature);
        break;
    case GLFW_KEY_I:
        f.coatingOffsetNm = std::clamp(f.coatingOffsetNm + (shift ? -10.0 : 10.0), -500.0, 500.0);
        std::snprintf(text, sizeof(text), "coating offset %+.0f nm", f.coatingOffsetNm);
        break;
    case GLFW_KEY_Y:
        f.coatings = f.coatings == "auto" || f.coatings == "on" ? "none"
                     : f.coatings == "none" || f.coatings == "off" ? "single"
                     : f.coatings == "single" ? "multi" : "auto";
        std::snprintf(text, sizeof(text), "coatings %s", f.coatings.c_str());
        break;
    case GLFW_KEY_G:
        f.grid = cycle<int>({0, 8, 16, 32, 64, 128}, f.grid, shift);
        std::snprintf(text, sizeof(text), "ray grid %s", f.grid ? (std::to_string(f.grid) + "^2").c_str() : "adaptive");
        break;
    case GLFW_KEY_Z:
        f.wavelengths = cycle<int>({0, 1, 2, 3, 4, 6, 8, 12, 16}, f.wavelengths, shift);
        std::snprintf(text, sizeof(text), "wavelengths %s", f.wavelengths ? std::to_string(f.wavelengths).c_str() : "auto");
        break;
    case GLFW_KEY_X:
        f.cullThreshold = cycle<double>({0.0, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1}, f.cullThreshold, shift);
        std::snprintf(text, sizeof(text), "culling threshold %g%s", f.cullThreshold, f.cullThreshold > 0 ? "" : " (off)");
        break;
    default: return false;
    }
    st.message = text;
    st.reinitFlare = true;
    return true;
}

} // namespace

void handleKey(int key, int mods, ViewState& st, render::Session& session, render::FrameSettings& settings,
               FlareHook& flare, render::LoadedScene& scene, FrameOptions& lensOptions) {
    const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
    if (flare.enabled && flareOptionKey(key, shift, st, flare, lensOptions.flare))
        return;
    switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(session.window(), GLFW_TRUE); break;
    case GLFW_KEY_R: st.reloadRequested = true; break;
    case GLFW_KEY_P: st.screenshotRequested = true; break;
    case GLFW_KEY_H:
    case GLFW_KEY_F1: st.help = !st.help; break;
    case GLFW_KEY_O: st.overlay = !st.overlay; break;
    case GLFW_KEY_C: st.crossSection = !st.crossSection; break;
    case GLFW_KEY_L:
        st.nextLens = true;
        st.lensStep = shift ? -1 : 1;
        break;
    case GLFW_KEY_T: settings.tonemapper = render::Tonemapper((int(settings.tonemapper) + 1) % 3); break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
        settings.ev100 += (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) ? 0.5 : -0.5; // brighter on +
        settings.exposure = scene::exposureFromEv100(float(settings.ev100));
        break;
    case GLFW_KEY_V:
        if (flare.enabled) {
            static const flare::FlareView order[] = {flare::FlareView::Beauty, flare::FlareView::Flare,
                                                     flare::FlareView::Reldist, flare::FlareView::Area,
                                                     flare::FlareView::Aperture, flare::FlareView::Grid};
            size_t i = 0;
            while (i < std::size(order) && order[i] != flare.view)
                ++i;
            flare.view = order[(i + 1) % std::size(order)];
            flare.solo = -1;
            st.browser.isolate = false;
            flare.attach(session);
        }
        break;
    case GLFW_KEY_N:
    case GLFW_KEY_RIGHT_BRACKET:
    case GLFW_KEY_LEFT_BRACKET:
        if (flare.enabled) {
            st.browser.step(key == GLFW_KEY_LEFT_BRACKET || (key == GLFW_KEY_N && shift) ? -1 : 1);
            st.browser.isolate = true;
            applySelection(st, flare, session);
        }
        break;
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER:
        if (flare.enabled && st.browser.selected) {
            st.browser.isolate = !st.browser.isolate;
            applySelection(st, flare, session);
        }
        break;
    case GLFW_KEY_B:
        if (flare.enabled) {
            st.browser.selected.reset();
            st.browser.isolate = false;
            applySelection(st, flare, session);
        }
        break;
    case GLFW_KEY_M:
        if (st.hasReference) {
            st.compare.mode = render::nextCompareMode(st.compare.mode);
            st.message = std::string("reference: ") + render::compareModeName(st.compare.mode);
        } else {
            st.message = "no reference image (--reference FILE.exr)";
        }
        break;
    case GLFW_KEY_COMMA:
    case GLFW_KEY_PERIOD:
        st.compare.wipeFraction = std::clamp(st.compare.wipeFraction + (key == GLFW_KEY_COMMA ? -0.05 : 0.05), 0.0, 1.0);
        break;
    case GLFW_KEY_W:
    case GLFW_KEY_A:
    case GLFW_KEY_S:
    case GLFW_KEY_D:
    case GLFW_KEY_Q:
    case GLFW_KEY_E: {
        // A step of 2% of the distance to the target (x5 with Shift), at least 1 cm.
        const double distance = glm::length(glm::dvec3(settings.camera.targetWorld - settings.camera.positionWorld));
        const double step = std::max(0.01, 0.02 * distance) * (shift ? 5.0 : 1.0);
        glm::dvec3 m(0.0);
        if (key == GLFW_KEY_W) m.z = step;
        if (key == GLFW_KEY_S) m.z = -step;
        if (key == GLFW_KEY_D) m.x = step;
        if (key == GLFW_KEY_A) m.x = -step;
        if (key == GLFW_KEY_E) m.y = step;
        if (key == GLFW_KEY_Q) m.y = -step;
        flyCamera(settings.camera, m);
        break;
    }
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT:
    case GLFW_KEY_UP:
    case GLFW_KEY_DOWN: turnSun(key, mods, settings, scene); break;
    default: break;
    }
}

} // namespace fl::app
