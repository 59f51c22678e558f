#pragma once
// Small lenses built in code for the optics tests, and the path of the repository's lens library.
#include "optics/lens.h"
#include "optics/lens_io.h"

#include "support/run_cli.h"

#include <string>

namespace fl::optics::test {

inline Surface sphere(double radiusMm, double thicknessMm, Medium after, double semiApertureMm) {
    Surface s;
    s.kind = radiusMm == 0.0 ? SurfaceKind::Flat : SurfaceKind::Spherical;
    s.radiusMm = radiusMm;
    s.thicknessMm = thicknessMm;
    s.mediumAfter = after;
    s.semiApertureMm = semiApertureMm;
    return s;
}

inline Surface stop(double thicknessMm, double semiApertureMm, Medium medium = Medium::air()) {
    Surface s;
    s.kind = SurfaceKind::Stop;
    s.thicknessMm = thicknessMm;
    s.mediumAfter = medium;
    s.semiApertureMm = semiApertureMm;
    return s;
}

inline Lens libraryLens(const std::string& file, int config = 1) {
    return readLens(fl::test::repoPath("lenses/" + file), {config});
}

inline std::string testData(const std::string& file) { return std::string(FLARELAB_TEST_DATA) + "/lenses/" + file; }

} // namespace fl::optics::test
