#pragma once
// Named quality presets of the ray-traced ghosts (`--flare-quality draft|default|quality`): the knobs that
// trade time for accuracy, chosen from the speed-against-accuracy benchmark (docs/PERFORMANCE.md, where
// each preset's time and error on the Nikon 28-75mm at 10 degrees are charted). Options given explicitly
// (--wavelengths, --grid, --cull-threshold) override the preset's.

#include "flare/flare_renderer.h"

#include <string>

namespace fl::flare {

enum class FlareQuality { Draft, Default, Quality };

// "draft", "default", "quality"; UserError (naming `option`) otherwise.
FlareQuality parseFlareQuality(const std::string& text, const std::string& option = "--flare-quality");
const char* flareQualityName(FlareQuality q);

// The preset's settings over `config`. wavelengths and fixedGrid are set only where `config` leaves them
// at 0 (automatic).
FlareConfig withFlareQuality(FlareConfig config, FlareQuality q);

} // namespace fl::flare
