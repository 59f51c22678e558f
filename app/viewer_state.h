#pragma once
// The viewer's state between frames (app/viewer.h): what the keys and the mouse change.

#include "viewer.h"

#include <string>
#include <utility>
#include <vector>

namespace fl::app {

struct ViewState {
    bool reloadRequested = false, screenshotRequested = false, nextLens = false;
    int lensStep = 1;                  // L: the next lens file of --lens-dir (+1), Shift+L the previous (-1)
    bool reinitFlare = false;          // a flare option changed: set the flare up again
    bool overlay = true, help = false, crossSection = false;
    GhostBrowser browser;
    bool hasReference = false;
    render::CompareSettings compare;
    overlay::TimeGraph graph{120};
    std::string shaderError;           // the last failed shader reload, shown until a reload works
    std::string message;               // the last change, shown in the overlay
    std::vector<std::pair<int, int>> pending; // key presses (key, mods) since the last frame
    // The mouse: its position, buttons held, and the motion since the last frame.
    double mouseX = 0.0, mouseY = 0.0;
    bool leftDown = false, rightDown = false, middleDown = false;
    int buttonMods = 0;                // modifiers when the button went down
    double dragX = 0.0, dragY = 0.0;   // pixels moved with a button held, since the last frame
};

// Applies one key press; flare option keys edit `lensOptions` and ask for reinitFlare.
void handleKey(int key, int mods, ViewState& st, render::Session& session, render::FrameSettings& settings,
               FlareHook& flare, render::LoadedScene& scene, FrameOptions& lensOptions);
// The sun toward a world direction (the scene's sun light follows).
void setSunDirection(glm::vec3 directionToSunWorld, render::FrameSettings& settings, render::LoadedScene& scene);

} // namespace fl::app
