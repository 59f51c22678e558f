#pragma once
// Running Blender on an exported script, and bringing its multilayer EXR back in flarelab's layers and
// units.

#include <map>
#include <string>

namespace fl::validation {

// "blender" on PATH (or $FLARELAB_BLENDER); throws UserError naming the Debian package when absent.
std::string findBlender(const std::string& requested);

// Runs `blender -b --factory-startup -noaudio -P script`, printing a progress line on stderr from its
// "Sample N/M" lines. Throws UserError with the tail of Blender's output when it exits non-zero or when
// the script raised (Blender exits 0 after a Python error unless told otherwise).
void runBlender(const std::string& blender, const std::string& scriptPath);

// Cycles' multilayer EXR (one view layer per light, "L<i>", plus "E" for emission when present) to
// flarelab's layers: beauty (default layer), direct_diffuse, direct_specular, indirect_diffuse,
// indirect_specular, emission, in pre-exposed nits: Cycles value * 683 * exposure. Light passes are
// Cycles' Direct (or Indirect) times Color (Blender manual, "Render Passes": the lighting passes are
// (Direct + Indirect) * Color). Direct passes: the sum over the light layers (in which emissive surfaces
// glow for the camera only). Indirect passes: that sum plus all of the emission layer E's light (what
// emissive surfaces cast, which flarelab does not compute). Emission: E's (else the first layer's).
// ambientExr (may be empty): the second render's EXR with view layers "WD" (diffuse closures only) and
// "WS" (glossy only) under a constant world, no lights, no shadows: layer `ambient` = WD's DiffDir *
// DiffCol + WS's GlossDir * GlossCol, flarelab's ambient term.
void convertCyclesExr(const std::string& blenderExr, const std::string& outExr, double exposure,
                      const std::map<std::string, std::string>& attributes, const std::string& ambientExr = "");

} // namespace fl::validation
