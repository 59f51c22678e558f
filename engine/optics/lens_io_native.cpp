// The native .lens format (documented in lenses/README.md): keyword lines, one surface block per
// `surface` line, '#' comment lines. Numbers are written in their shortest exact form, so
// read -> write -> read gives the identical lens.
#include "optics/lens_io.h"
#include "optics/lens_io_util.h"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace fl::optics {
namespace {

using detail::LineContext;

const char* kindName(SurfaceKind k) {
    switch (k) {
    case SurfaceKind::Spherical: return "spherical";
    case SurfaceKind::Flat: return "flat";
    case SurfaceKind::Asphere: return "asphere";
    case SurfaceKind::Stop: return "stop";
    case SurfaceKind::ExtendedAsphere: return "extended_asphere";
    case SurfaceKind::OddAsphere: return "odd_asphere";
    }
    return "?";
}

// The rest of a line after its keyword, trimmed.
std::string restAfterKeyword(const std::string& line, const std::string& keyword) {
    return trim(trim(line).substr(keyword.size()));
}

// Drops a trailing " # comment" from a keyword line.
std::string stripComment(const std::string& line) {
    const size_t hash = line.find('#');
    return hash == std::string::npos ? line : line.substr(0, hash);
}

struct SurfaceSeen {
    bool radius = false, thickness = false, medium = false, aperture = false, normRadius = false;
    int line = 0;
};

void finishSurface(const LineContext& ctx, Lens& lens, const SurfaceSeen& seen) {
    if (lens.surfaces.empty()) return;
    const Surface& s = lens.surfaces.back();
    LineContext at{ctx.file, seen.line};
    const bool curved = s.kind == SurfaceKind::Spherical || s.isAspheric();
    if (curved && !seen.radius) at.fail("surface without radius_mm (0 for an asphere on a flat base)");
    if (s.isExtended() && !seen.normRadius) at.fail("extended asphere without norm_radius_mm");
    if (s.isExtended() && s.extendedTermsMm.empty()) at.fail("extended asphere without terms");
    if (!seen.thickness) at.fail("surface without thickness_mm");
    if (!seen.aperture) at.fail("surface without semi_aperture_mm");
    if (!s.isStop() && !seen.medium) at.fail("surface without medium (write 'medium air' for air)");
}

void parseSurfaceKey(const LineContext& ctx, Lens& lens, SurfaceSeen& seen, const std::vector<std::string>& t) {
    Surface& s = lens.surfaces.back();
    const std::string& key = t[0];
    auto want = [&](size_t n) {
        if (t.size() != n) ctx.fail("'" + key + "' expects " + std::to_string(n - 1) + " value(s)");
    };
    if (key == "radius_mm") {
        want(2), s.radiusMm = ctx.number(t[1], "radius_mm"), seen.radius = true;
    } else if (key == "thickness_mm") {
        want(2), s.thicknessMm = ctx.number(t[1], "thickness_mm"), seen.thickness = true;
    } else if (key == "semi_aperture_mm") {
        want(2), s.semiApertureMm = ctx.number(t[1], "semi_aperture_mm"), seen.aperture = true;
    } else if ((key == "conic" || key == "asphere") && !s.isAspheric()) {
        // They only act on an asphere: elsewhere they were read, ignored and dropped on writing (fuzzing).
        ctx.fail("'" + key + "' on a " + kindName(s.kind) + " surface (write 'surface asphere')");
    } else if (key == "conic") {
        want(2), s.conic = ctx.number(t[1], "conic");
    } else if (key == "norm_radius_mm") {
        if (!s.isExtended()) ctx.fail("'norm_radius_mm' on a surface that is not an extended asphere");
        want(2), s.normRadiusMm = ctx.number(t[1], "norm_radius_mm"), seen.normRadius = true;
    } else if (key == "terms") {
        if (!s.isExtended()) ctx.fail("'terms' on a surface that is not an extended asphere");
        if (t.size() < 2 || t.size() > size_t(kMaxExtendedTerms) + 1)
            ctx.fail("'terms' expects 1.." + std::to_string(kMaxExtendedTerms) + " values");
        s.extendedTermsMm.clear();
        for (size_t i = 1; i < t.size(); ++i) s.extendedTermsMm.push_back(ctx.number(t[i], "terms"));
    } else if (key == "asphere") {
        if (s.kind != SurfaceKind::Asphere) ctx.fail("'asphere' on a surface that is not an even asphere");
        want(1 + kAsphereTerms);
        for (int i = 0; i < kAsphereTerms; ++i)
            s.asphereCoefficients[static_cast<size_t>(i)] = ctx.number(t[static_cast<size_t>(i) + 1], "asphere");
    } else if (key == "medium") {
        seen.medium = true;
        if (t.size() == 2 && t[1] == "air") s.mediumAfter = Medium::air();
        else if (t.size() == 2) s.mediumAfter = Medium{ctx.number(t[1], "nd"), 0.0};
        else if (t.size() == 3) s.mediumAfter = Medium{ctx.number(t[1], "nd"), ctx.number(t[2], "vd")};
        else ctx.fail("'medium' expects 'air', 'ND' or 'ND VD'");
    } else if (key == "coating") {
        Coating c;
        if (t.size() == 2 && t[1] == "none") {
        } else if ((t.size() == 4 || t.size() == 5) && t[1] == "single") {
            c.kind = CoatingKind::SingleLayer;
            c.designWavelengthNm = ctx.number(t[2], "coating wavelength");
            c.layerIndex = t[3] == "ideal" ? 0.0 : ctx.number(t[3], "coating index");
            if (t.size() == 5) c.thicknessNm = ctx.number(t[4], "coating thickness");
        } else if (t.size() >= 4 && t[1] == "layers" && t.size() % 2 == 0) {
            c.kind = CoatingKind::Multilayer;
            limits::checkAtMost(ctx.file.path, ctx.line, "the number of coating layers", (t.size() - 2) / 2,
                                limits::kMaxCoatingLayers);
            for (size_t i = 2; i + 1 < t.size(); i += 2)
                c.layers.push_back({ctx.number(t[i], "layer index"), ctx.number(t[i + 1], "layer thickness")});
        } else {
            ctx.fail("'coating' expects 'none', 'single NM INDEX|ideal [THICKNESS_NM]' or "
                     "'layers INDEX THICKNESS_NM ...'");
        }
        s.coating = c;
    } else {
        ctx.fail("unknown keyword '" + key + "' in a surface");
    }
}

} // namespace

std::string formatNumber(double value) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    return std::string(buffer, result.ptr);
}

Lens parseLensNative(const TextFile& file) {
    Lens lens;
    SurfaceSeen seen;
    bool sawHeader = false;
    LineContext ctx{file, 0};
    for (size_t i = 0; i < file.lines.size(); ++i) {
        ctx.line = static_cast<int>(i) + 1;
        const std::string line = trim(file.lines[i]);
        if (line.empty() || line[0] == '#') continue;
        const std::vector<std::string> t = splitWhitespace(stripComment(line));
        const std::string& key = t[0];
        if (!sawHeader) {
            if (key != "flarelab-lens" || t.size() != 2 || t[1] != "1")
                ctx.fail("expected the header 'flarelab-lens 1'");
            sawHeader = true;
            continue;
        }
        auto want = [&](size_t n) {
            if (t.size() != n) ctx.fail("'" + key + "' expects " + std::to_string(n - 1) + " value(s)");
        };
        if (key == "surface") {
            finishSurface(ctx, lens, seen);
            want(2);
            limits::checkAtMost(file.path, ctx.line, "the number of surfaces", lens.surfaces.size() + 1, limits::kMaxLensSurfaces);

            Surface s;
            if (t[1] == "spherical") s.kind = SurfaceKind::Spherical;
            else if (t[1] == "flat") s.kind = SurfaceKind::Flat;
            else if (t[1] == "asphere") s.kind = SurfaceKind::Asphere;
            else if (t[1] == "stop") s.kind = SurfaceKind::Stop;
            else if (t[1] == "extended_asphere") s.kind = SurfaceKind::ExtendedAsphere;
            else if (t[1] == "odd_asphere") s.kind = SurfaceKind::OddAsphere;
            else ctx.fail("unknown surface kind '" + t[1] +
                          "' (spherical, flat, asphere, extended_asphere, odd_asphere, stop)");
            if (s.isStop()) s.mediumAfter = lens.surfaces.empty() ? Medium::air() : lens.surfaces.back().mediumAfter;
            lens.surfaces.push_back(s);
            seen = SurfaceSeen{};
            seen.line = ctx.line;
        } else if (!lens.surfaces.empty()) {
            parseSurfaceKey(ctx, lens, seen, t);
        } else if (key == "name") {
            lens.name = restAfterKeyword(line, key);
        } else if (key == "source") {
            lens.source = restAfterKeyword(line, key);
        } else if (key == "note") {
            lens.notes.push_back(restAfterKeyword(line, key));
        } else if (key == "focal_length_mm") {
            want(2), lens.nominalFocalLengthMm = ctx.number(t[1], key.c_str());
        } else if (key == "f_number") {
            want(2), lens.nominalFNumber = ctx.number(t[1], key.c_str());
        } else if (key == "sensor_mm") {
            want(3), lens.sensorWidthMm = ctx.number(t[1], "sensor width"), lens.sensorHeightMm = ctx.number(t[2], "sensor height");
        } else if (key == "sensor_distance_mm") {
            want(2);
            if (t[1] == "focus") lens.sensorDistanceMm.reset();
            else lens.sensorDistanceMm = ctx.number(t[1], key.c_str());
        } else if (key == "coating_offset_nm") {
            want(2), lens.coatingThicknessOffsetNm = ctx.number(t[1], key.c_str());
        } else {
            ctx.fail("unknown keyword '" + key + "'");
        }
    }
    if (!sawHeader) throwUserError(file.path, 0, "empty lens file (expected the header 'flarelab-lens 1')");
    finishSurface(ctx, lens, seen);
    validateLens(lens, file.path);
    return lens;
}

std::string formatLensNative(const Lens& lens) {
    std::ostringstream o;
    auto n = [](double v) { return formatNumber(v); };
    o << "# flarelab lens prescription (format: lenses/README.md). Units: mm, nm. Surfaces run from the\n"
         "# object side to the sensor; thickness_mm is the axial gap to the next surface.\n";
    o << "flarelab-lens 1\n";
    o << "name " << lens.name << "\n";
    if (!lens.source.empty()) o << "source " << lens.source << "\n";
    for (const std::string& note : lens.notes) o << "note " << note << "\n";
    if (lens.nominalFocalLengthMm != 0.0) o << "focal_length_mm " << n(lens.nominalFocalLengthMm) << "\n";
    if (lens.nominalFNumber != 0.0) o << "f_number " << n(lens.nominalFNumber) << "\n";
    o << "sensor_mm " << n(lens.sensorWidthMm) << " " << n(lens.sensorHeightMm) << "\n";
    o << "sensor_distance_mm " << (lens.sensorDistanceMm ? n(*lens.sensorDistanceMm) : "focus") << "\n";
    if (lens.coatingThicknessOffsetNm != 0.0) o << "coating_offset_nm " << n(lens.coatingThicknessOffsetNm) << "\n";
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        const Surface& s = lens.surfaces[i];
        o << "\nsurface " << kindName(s.kind) << "  # " << (i + 1) << "\n";
        if (s.kind == SurfaceKind::Spherical || s.isAspheric()) o << "  radius_mm " << n(s.radiusMm) << "\n";
        if (s.isAspheric()) o << "  conic " << n(s.conic) << "\n";
        if (s.kind == SurfaceKind::Asphere) {
            o << "  asphere";
            for (double a : s.asphereCoefficients) o << " " << n(a);
            o << "\n";
        }
        if (s.isExtended()) {
            o << "  norm_radius_mm " << n(s.normRadiusMm) << "\n  terms";
            for (double a : s.extendedTermsMm) o << " " << n(a);
            o << "\n";
        }
        o << "  thickness_mm " << n(s.thicknessMm) << "\n";
        if (!s.isStop()) {
            if (s.mediumAfter.isAir() && s.mediumAfter.abbeVd == 0.0) o << "  medium air\n";
            else if (s.mediumAfter.abbeVd == 0.0) o << "  medium " << n(s.mediumAfter.nd) << "\n";
            else o << "  medium " << n(s.mediumAfter.nd) << " " << n(s.mediumAfter.abbeVd) << "\n";
        }
        o << "  semi_aperture_mm " << n(s.semiApertureMm) << "\n";
        const Coating& c = s.coating;
        if (c.kind == CoatingKind::SingleLayer) {
            o << "  coating single " << n(c.designWavelengthNm) << " " << (c.layerIndex == 0.0 ? "ideal" : n(c.layerIndex));
            if (c.thicknessNm != 0.0) o << " " << n(c.thicknessNm);
            o << "\n";
        } else if (c.kind == CoatingKind::Multilayer) {
            o << "  coating layers";
            for (const CoatingLayer& l : c.layers) o << " " << n(l.index) << " " << n(l.thicknessNm);
            o << "\n";
        }
    }
    return o.str();
}

void writeLensNative(const Lens& lens, const std::filesystem::path& path) {
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        out << formatLensNative(lens);
        if (!out) throwUserError(path.string() + ": cannot write");
    }
    std::filesystem::rename(tmp, path);
}

} // namespace fl::optics
