// Zemax OpticStudio .zmx (sequential) import. Supported: SURF blocks with TYPE STANDARD or EVENASPH,
// CURV, CONI, PARM (EVENASPH: r^2 .. r^16), DISZ (INFINITY for the object), GLAS ___BLANK (nd, Vd), DIAM
// (semi-diameter), STOP, UNIT (MM, CM, IN, METER converted to mm), FNUM, NAME, MNUM with THIC and SDIA rows.
// Surface 0 is the object (at infinity), the last SURF is the image plane. Everything else that changes
// the optics (other surface types, catalogue glasses, mirrors, unsupported multi-configuration operands,
// named coatings) is an error at its line.
#include "optics/lens_io.h"
#include "optics/lens_io_util.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace fl::optics {
namespace {

using detail::LineContext;

struct ZemaxSurface {
    int line = 0, thicknessLine = 0;
    std::string type = "STANDARD";
    double curvature = 0.0, conic = 0.0, thickness = 0.0, semiDiameter = 0.0;
    bool infiniteThickness = false, stop = false, hasGlass = false;
    std::set<std::string> keys; // the rows of the block, to tell a block cut short
    std::array<double, kAsphereTerms> parm{};
    Medium glass = Medium::air();
};

struct ConfigRow {
    int line;
    long surface;
    double value;
};

double unitToMm(const LineContext& ctx, const std::string& unit) {
    if (unit == "MM") return 1.0;
    if (unit == "CM") return 10.0;
    if (unit == "IN") return 25.4;
    if (unit == "METER" || unit == "M") return 1000.0;
    ctx.fail("unsupported lens unit '" + unit + "' (MM, CM, IN, METER)");
}

void parseGlass(const LineContext& ctx, ZemaxSurface& s, const std::vector<std::string>& t) {
    if (t.size() < 2) ctx.fail("GLAS without a glass");
    if (t[1] == "MIRROR") ctx.fail("reflective surface (GLAS MIRROR): mirrors are not supported");
    if (t[1] != "___BLANK")
        ctx.fail("catalogue glass '" + t[1] + "' is not supported: use a model glass (___BLANK nd vd)");
    if (t.size() < 6) ctx.fail("GLAS ___BLANK needs nd and Vd");
    const double nd = ctx.number(t[4], "nd");
    const double vd = ctx.number(t[5], "Vd");
    if (nd < 0.0) ctx.fail("negative index (a mirror in a reflective design): mirrors are not supported");
    if (nd < 1.0) ctx.fail("index below 1");
    if (vd < 0.0) ctx.fail("negative Abbe number");
    s.glass = Medium{nd, nd == 1.0 ? 0.0 : vd};
    s.hasGlass = true;
}

// A file cut short (a download stopped, a copy of the first part) reads as a lens with fewer surfaces. What
// can be seen: the file ends inside its last SURF block and that block lacks one of the rows that shape the
// optics (TYPE, CURV, DISZ, DIAM) which every other block has (OpticStudio writes them for each surface, the
// image included). A cut that falls between two blocks, or after the last of those rows, cannot be told
// from a shorter lens: the format holds no surface count.
void checkLastBlockComplete(const TextFile& file, const std::vector<ZemaxSurface>& surfs) {
    if (surfs.size() < 2) return;
    std::set<std::string> common = {"TYPE", "CURV", "DISZ", "DIAM"};
    for (size_t i = 0; i + 1 < surfs.size(); ++i) {
        std::set<std::string> both;
        for (const std::string& k : surfs[i].keys)
            if (common.count(k)) both.insert(k);
        common = std::move(both);
    }
    std::string missing;
    for (const std::string& k : common)
        if (!surfs.back().keys.count(k)) missing += (missing.empty() ? "" : ", ") + k;
    if (!missing.empty())
        LineContext{file, surfs.back().line}.fail(
            "the file ends inside SURF " + std::to_string(surfs.size() - 1) + ", which lacks the " + missing +
            " row(s) every other surface has: the file seems cut short");
}

} // namespace

Lens parseLensZemax(const TextFile& file, int config) {
    std::vector<ZemaxSurface> surfs;
    std::map<long, ConfigRow> thic, sdia; // for the chosen configuration
    Lens lens;
    double mmPerUnit = 1.0;
    long configs = 0;
    LineContext ctx{file, 0};
    bool inSurface = false;
    for (size_t i = 0; i < file.lines.size(); ++i) {
        ctx.line = static_cast<int>(i) + 1;
        const std::string& raw = file.lines[i];
        const std::vector<std::string> t = splitWhitespace(raw);
        if (t.empty()) continue;
        const std::string& key = t[0];
        const bool indented = !raw.empty() && (raw[0] == ' ' || raw[0] == '\t');
        if (key == "SURF") {
            if (t.size() < 2 || ctx.integer(t[1], "SURF") != static_cast<long>(surfs.size()))
                ctx.fail("SURF numbers must run 0, 1, 2, ...");
            limits::checkAtMost(file.path, ctx.line, "the number of SURF blocks", surfs.size() + 1,
                                limits::kMaxLensSurfaces + 2);
            surfs.push_back({});
            surfs.back().line = ctx.line;
            inSurface = true;
            continue;
        }
        if (inSurface && !indented) inSurface = false;
        if (inSurface) {
            ZemaxSurface& s = surfs.back();
            s.keys.insert(key);
            if (key == "TYPE") {
                if (t.size() < 2) ctx.fail("TYPE without a value");
                if (t[1] != "STANDARD" && t[1] != "EVENASPH")
                    ctx.fail("unsupported surface type '" + t[1] + "' (STANDARD, EVENASPH)");
                s.type = t[1];
            } else if (key == "CURV") {
                if (t.size() < 2) ctx.fail("CURV without a value");
                s.curvature = ctx.number(t[1], "CURV");
            } else if (key == "CONI") {
                if (t.size() < 2) ctx.fail("CONI without a value");
                s.conic = ctx.number(t[1], "CONI");
            } else if (key == "PARM") {
                if (t.size() < 3) ctx.fail("PARM needs an index and a value");
                const long k = ctx.integer(t[1], "PARM index");
                const double v = ctx.number(t[2], "PARM");
                if (k < 1 || k > kAsphereTerms) {
                    if (v != 0.0) ctx.fail("PARM " + t[1] + " is not an even-asphere coefficient (1..8)");
                } else {
                    s.parm[static_cast<size_t>(k - 1)] = v;
                }
            } else if (key == "DISZ") {
                if (t.size() < 2) ctx.fail("DISZ without a value");
                s.thicknessLine = ctx.line;
                if (t[1] == "INFINITY") s.infiniteThickness = true;
                else s.thickness = ctx.number(t[1], "DISZ");
            } else if (key == "GLAS") {
                parseGlass(ctx, s, t);
            } else if (key == "DIAM") {
                if (t.size() < 2) ctx.fail("DIAM without a value");
                s.semiDiameter = ctx.number(t[1], "DIAM");
            } else if (key == "STOP") {
                s.stop = true;
            } else if (key == "COAT") {
                if (t.size() > 1 && t[1] != "NONE")
                    ctx.fail("named coating '" + t[1] + "' is not supported (define coatings in the .lens file)");
            }
            // Other rows (HIDE, MIRR display settings, POPS, SLAB, FLAP, ...) do not change the optics.
            continue;
        }
        if (key == "UNIT") {
            if (t.size() < 2) ctx.fail("UNIT without a value");
            mmPerUnit = unitToMm(ctx, t[1]);
        } else if (key == "NAME") {
            lens.name = trim(trim(raw).substr(4));
        } else if (key == "NOTE" && t.size() > 2) {
            lens.notes.push_back(trim(trim(raw).substr(4 + 1 + t[1].size())));
        } else if (key == "FNUM") {
            if (t.size() < 2) ctx.fail("FNUM without a value");
            lens.nominalFNumber = ctx.number(t[1], "FNUM");
        } else if (key == "MODE" && t.size() > 1 && t[1] != "SEQ") {
            ctx.fail("non-sequential files are not supported");
        } else if (key == "MNUM") {
            if (t.size() < 2) ctx.fail("MNUM without a value");
            configs = ctx.integer(t[1], "MNUM");
            if (configs < 0) ctx.fail("MNUM must be >= 0");
            limits::checkAtMost(file.path, ctx.line, "MNUM (configurations)", uint64_t(configs),
                                limits::kMaxZemaxConfigurations);
        } else if (key == "THIC" || key == "SDIA") {
            if (t.size() < 4) ctx.fail(key + " needs surface, configuration and value");
            const long surface = ctx.integer(t[1], "surface");
            const long c = ctx.integer(t[2], "configuration");
            const double v = ctx.number(t[3], key.c_str());
            if (c == config) (key == "THIC" ? thic : sdia)[surface] = ConfigRow{ctx.line, surface, v};
        } else if (key == "CRVT" || key == "GLSS" || key == "PRAM" || key == "CONN" || key == "APER" ||
                   key == "PAR1" || key == "PAR2") {
            if (configs > 0) ctx.fail("multi-configuration operand '" + key + "' is not supported (THIC, SDIA)");
        }
    }
    ctx.line = 0;
    if (inSurface) checkLastBlockComplete(file, surfs);
    if (surfs.size() < 3) ctx.fail("a lens needs an object, at least one surface and an image (SURF rows)");
    if (configs == 0 && config != 1) ctx.fail("configuration " + std::to_string(config) + " asked for, but the file has one");
    if (configs > 0 && (config < 1 || config > configs))
        ctx.fail("configuration " + std::to_string(config) + " out of range 1.." + std::to_string(configs));
    for (const auto& [surface, row] : thic) {
        if (surface < 0 || surface >= static_cast<long>(surfs.size())) LineContext{file, row.line}.fail("THIC surface out of range");
        ZemaxSurface& z = surfs[static_cast<size_t>(surface)];
        z.thickness = row.value, z.infiniteThickness = false, z.thicknessLine = row.line;
    }
    for (const auto& [surface, row] : sdia) {
        if (surface < 0 || surface >= static_cast<long>(surfs.size())) LineContext{file, row.line}.fail("SDIA surface out of range");
        surfs[static_cast<size_t>(surface)].semiDiameter = row.value;
    }
    if (surfs.front().hasGlass && !surfs.front().glass.isAir())
        LineContext{file, surfs.front().line}.fail("the object space must be air");
    const double s = mmPerUnit;
    for (size_t i = 1; i + 1 < surfs.size(); ++i) {
        const ZemaxSurface& z = surfs[i];
        LineContext at{file, z.line};
        const LineContext atThickness{file, z.thicknessLine ? z.thicknessLine : z.line};
        if (z.infiniteThickness) atThickness.fail("infinite thickness inside the lens");
        if (!(z.semiDiameter > 0.0)) at.fail("missing semi-diameter (DIAM)");
        if (z.thickness < 0.0) atThickness.fail("negative thickness (reflective or folded designs are not supported)");
        Surface out;
        if (z.stop) {
            if (z.curvature != 0.0 || z.type != "STANDARD") at.fail("a curved or aspheric aperture stop is not supported");
            if (z.hasGlass && !(z.glass == lens.mediumBefore(static_cast<int>(i - 1))))
                at.fail("the medium must not change at the aperture stop");
            out.kind = SurfaceKind::Stop;
        } else if (z.type == "EVENASPH") {
            out.kind = SurfaceKind::Asphere;
            out.radiusMm = z.curvature == 0.0 ? 0.0 : s / z.curvature;
            if (z.curvature == 0.0) at.fail("a flat even asphere is not supported (base radius 0)");
            out.conic = z.conic;
            // a_i multiplies r^(2i): in mm it scales by s^(1-2i).
            for (int k = 0; k < kAsphereTerms; ++k)
                out.asphereCoefficients[static_cast<size_t>(k)] = z.parm[static_cast<size_t>(k)] * std::pow(s, 1 - 2 * (k + 1));
        } else {
            if (z.conic != 0.0) at.fail("a conic on a STANDARD surface is not supported (use EVENASPH)");
            out.kind = z.curvature == 0.0 ? SurfaceKind::Flat : SurfaceKind::Spherical;
            out.radiusMm = z.curvature == 0.0 ? 0.0 : s / z.curvature;
        }
        out.thicknessMm = z.thickness * s;
        out.semiApertureMm = z.semiDiameter * s;
        out.mediumAfter = z.glass;
        if (out.isStop()) out.mediumAfter = lens.mediumBefore(static_cast<int>(i - 1));
        lens.surfaces.push_back(out);
    }
    if (lens.name.empty()) lens.name = std::filesystem::path(file.path).stem().string();
    lens.source = "Zemax file " + std::filesystem::path(file.path).filename().string() +
                  (configs > 0 ? ", configuration " + std::to_string(config) + " of " + std::to_string(configs) : "");
    validateLens(lens, file.path);
    return lens;
}

} // namespace fl::optics
