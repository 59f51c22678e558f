// The project's prescription tables (.csv): a header row naming the columns
// radius_mm,thickness_mm,nd,abbe,semi_aperture_mm,coating_nm,kind, then one surface a row, front to back.
// '#' lines are comments (kept as notes). radius 0 = flat; kind "stop" marks the aperture stop; an empty
// abbe means no dispersion data; coating_nm, when given, is a quarter-wave MgF2 single layer designed
// for that wavelength.
#include "optics/lens_io.h"
#include "optics/lens_io_util.h"

#include <filesystem>

namespace fl::optics {
namespace {

const std::vector<std::string> kColumns = {"radius_mm", "thickness_mm", "nd", "abbe", "semi_aperture_mm", "coating_nm", "kind"};

std::vector<std::string> splitCommas(const std::string& line) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t comma = line.find(',', start);
        out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

} // namespace

Lens parseLensCsv(const TextFile& file) {
    Lens lens;
    lens.name = std::filesystem::path(file.path).stem().string();
    lens.source = "table " + std::filesystem::path(file.path).filename().string();
    detail::LineContext ctx{file, 0};
    bool sawHeader = false;
    for (size_t i = 0; i < file.lines.size(); ++i) {
        ctx.line = static_cast<int>(i) + 1;
        const std::string line = trim(file.lines[i]);
        if (line.empty()) continue;
        if (line[0] == '#') {
            lens.notes.push_back(trim(line.substr(1)));
            continue;
        }
        const std::vector<std::string> c = splitCommas(line);
        if (!sawHeader) {
            if (c != kColumns) ctx.fail("expected the header row radius_mm,thickness_mm,nd,abbe,semi_aperture_mm,coating_nm,kind");
            sawHeader = true;
            continue;
        }
        if (c.size() != kColumns.size())
            ctx.fail("expected 7 columns, found " + std::to_string(c.size()) +
                     (c.size() > kColumns.size() ? " (decimal commas are not accepted)" : ""));
        for (int k : {0, 1, 2, 4})
            if (c[static_cast<size_t>(k)].empty()) ctx.fail("missing " + kColumns[static_cast<size_t>(k)]);
        limits::checkAtMost(file.path, ctx.line, "the number of surfaces", lens.surfaces.size() + 1, limits::kMaxLensSurfaces);
        Surface s;
        s.radiusMm = ctx.number(c[0], "radius_mm");
        s.thicknessMm = ctx.number(c[1], "thickness_mm");
        const double nd = ctx.number(c[2], "nd");
        const double abbe = c[3].empty() ? 0.0 : ctx.number(c[3], "abbe");
        s.semiApertureMm = ctx.number(c[4], "semi_aperture_mm");
        if (nd < 1.0) ctx.fail("nd must be >= 1 (mirrors are not supported)");
        if (abbe < 0.0) ctx.fail("negative abbe");
        if (s.thicknessMm < 0.0) ctx.fail("negative thickness (reflective or folded designs are not supported)");
        if (!(s.semiApertureMm > 0.0)) ctx.fail("semi_aperture_mm must be > 0");
        if (c[6] == "stop") {
            if (s.radiusMm != 0.0) ctx.fail("the stop must have radius 0");
            s.kind = SurfaceKind::Stop;
            s.mediumAfter = lens.mediumBefore(static_cast<int>(lens.surfaces.size()));
            if (!(Medium{nd, abbe} == s.mediumAfter)) ctx.fail("the medium must not change at the stop");
        } else if (c[6].empty()) {
            s.kind = s.radiusMm == 0.0 ? SurfaceKind::Flat : SurfaceKind::Spherical;
            s.mediumAfter = Medium{nd, nd == 1.0 ? 0.0 : abbe};
        } else {
            ctx.fail("unknown kind '" + c[6] + "' (empty or stop)");
        }
        if (!c[5].empty()) {
            s.coating.kind = CoatingKind::SingleLayer;
            s.coating.designWavelengthNm = ctx.number(c[5], "coating_nm");
            s.coating.layerIndex = kMgF2Index;
            if (!(s.coating.designWavelengthNm > 0.0)) ctx.fail("coating_nm must be > 0");
        }
        lens.surfaces.push_back(s);
    }
    if (!sawHeader) throwUserError(file.path, 0, "no header row (radius_mm,thickness_mm,...)");
    if (lens.surfaces.empty()) throwUserError(file.path, 0, "no surfaces");
    validateLens(lens, file.path);
    return lens;
}

} // namespace fl::optics
