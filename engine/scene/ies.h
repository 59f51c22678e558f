#pragma once
// IES LM-63 photometric files (LM-63-1986 without a version line, IESNA91, LM-63-1995, -2002, -2019),
// photometric types C and B. Layout: docs/FACTS.md, "IES LM-63 layout".
//
// Angles: type C, vertical 0 = nadir = the light's aim (-Z of its node), horizontal 0 along the node's +X,
// 90 along +Y. Type B: horizontal angle H turns about the node's Y axis (0 = aim, +90 toward +X), vertical
// V is the elevation from the XZ plane toward +Y. Values are candela * multiplier * ballast factor; zero
// outside the measured vertical range. TILT=NONE and TILT=INCLUDE (read and kept, not applied: the
// luminaire is taken as mounted in its design orientation); TILT=<file> is an error.

#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace fl::scene {

enum class IesPhotometricType { C = 1, B = 2 };

struct IesProfile {
    std::string path;
    std::string version;                    // "LM-63-2002", "IESNA91", "" for none
    IesPhotometricType type = IesPhotometricType::C;
    double lumensPerLamp = -1.0;            // -1: absolute photometry
    double candelaScale = 1.0;              // multiplier * ballast factor (already applied below)
    std::vector<double> verticalDeg;        // as in the file
    std::vector<double> horizontalDeg;      // as in the file
    std::vector<double> candela;            // [h * verticalDeg.size() + v], scaled
    std::vector<double> tiltAnglesDeg, tiltFactors; // TILT=INCLUDE data, not applied
    double maxCandela = 0.0;

    // Bilinear on the file's grid, the symmetric cases mirrored; angles in the file's own system.
    double candelaAt(double verticalDeg, double horizontalDeg) const;
    // In the light's frame (aim -Z, reference +X): any non-zero vector.
    double candelaInDirection(const glm::dvec3& directionLight) const;
};

IesProfile parseIes(const std::vector<std::string>& lines, const std::string& path);
IesProfile loadIes(const std::filesystem::path& path);

// A regular table of candela over the sphere for a GPU texture (R32F, no normalisation), type-C style
// angles in the light's frame whatever the file's type: texel (i, j) holds the value at vertical
// i * 180 / (verticalCount - 1) degrees from the aim and horizontal j * 360 / (horizontalCount - 1) degrees
// from +X (the last column repeats the first). Sample a linear-filtered texture at
// u = (vDeg / 180 * (verticalCount - 1) + 0.5) / verticalCount, likewise v for the horizontal angle.
struct IesTable {
    int verticalCount = 0;      // texture width
    int horizontalCount = 0;    // texture height (1 for an axially symmetric profile)
    std::vector<float> candela; // [j * verticalCount + i]
    float maxCandela = 0.0f;
};
IesTable makeIesTable(const IesProfile& profile, int verticalCount = 181, int horizontalCount = 361);

} // namespace fl::scene
