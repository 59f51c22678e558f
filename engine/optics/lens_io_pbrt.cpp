// pbrt-v3/v4 lens tables (.dat): one interface a row, front to back: radius (mm, 0 = flat), thickness to
// the next interface (mm), eta of the medium after it (0 = the aperture stop) and the clear aperture
// DIAMETER (mm). '#' starts a comment. pbrt focuses by replacing the last thickness, so the sensor goes to
// the paraxial focus here as well. The format has no Abbe numbers: the lens has no dispersion data.
#include "optics/lens_io.h"
#include "optics/lens_io_util.h"

#include <filesystem>

namespace fl::optics {

Lens parseLensPbrt(const TextFile& file) {
    Lens lens;
    lens.name = std::filesystem::path(file.path).stem().string();
    lens.source = "pbrt lens file " + std::filesystem::path(file.path).filename().string();
    detail::LineContext ctx{file, 0};
    for (size_t i = 0; i < file.lines.size(); ++i) {
        ctx.line = static_cast<int>(i) + 1;
        std::string line = trim(file.lines[i]);
        if (line.empty()) continue;
        if (line[0] == '#') {
            const std::string note = trim(line.substr(1));
            if (!note.empty()) lens.notes.push_back(note);
            continue;
        }
        const std::vector<std::string> t = splitWhitespace(line);
        if (t.size() != 4) ctx.fail("expected 4 numbers (radius thickness eta aperture-diameter), found " + std::to_string(t.size()));
        limits::checkAtMost(file.path, ctx.line, "the number of surfaces", lens.surfaces.size() + 1, limits::kMaxLensSurfaces);
        Surface s;
        s.radiusMm = ctx.number(t[0], "radius");
        s.thicknessMm = ctx.number(t[1], "thickness");
        const double eta = ctx.number(t[2], "eta");
        s.semiApertureMm = 0.5 * ctx.number(t[3], "aperture diameter");
        if (s.thicknessMm < 0.0) ctx.fail("negative thickness (reflective or folded designs are not supported)");
        if (!(s.semiApertureMm > 0.0)) ctx.fail("aperture diameter must be > 0");
        if (eta == 0.0) {
            if (s.radiusMm != 0.0) ctx.fail("the aperture stop (eta 0) must have radius 0");
            s.kind = SurfaceKind::Stop;
            s.mediumAfter = lens.mediumBefore(static_cast<int>(lens.surfaces.size()));
        } else {
            if (eta < 1.0) ctx.fail("eta must be >= 1 (0 marks the stop; mirrors are not supported)");
            s.kind = s.radiusMm == 0.0 ? SurfaceKind::Flat : SurfaceKind::Spherical;
            s.mediumAfter = Medium{eta, 0.0};
        }
        lens.surfaces.push_back(s);
    }
    if (lens.surfaces.empty()) throwUserError(file.path, 0, "no lens rows");
    validateLens(lens, file.path);
    return lens;
}

} // namespace fl::optics
