// flarelab lens info|draw|convert|list: the optics core on the command line.
#include "commands.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "optics/ghosts.h"
#include "optics/lens_catalogue.h"
#include "optics/lens_draw.h"
#include "optics/lens_io.h"
#include "optics/paraxial.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

namespace fl::app {
namespace {

struct LensArgs {
    std::string file;
    int config = 1;
};

void addLensArgs(CLI::App* cmd, LensArgs& a) {
    cmd->add_option("file", a.file, "Lens file (.lens .zmx .dat .csv)")->required();
    cmd->add_option("--config", a.config, "Zemax configuration (zoom position), 1-based")->check(CLI::PositiveNumber);
}

// One line per aspheric surface: its kind, terms and normalisation radius.
std::vector<std::string> asphereLines(const optics::Lens& lens) {
    std::vector<std::string> lines;
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        const optics::Surface& s = lens.surfaces[i];
        if (!s.isAspheric()) continue;
        char text[256];
        if (s.isExtended())
            std::snprintf(text, sizeof(text), "surface %zu: %s, %zu terms of (r / %.6g mm)^%s, conic %.6g%s%s", i + 1,
                          optics::surfaceKindLabel(s.kind), s.extendedTermsMm.size(), s.normRadiusMm,
                          s.kind == optics::SurfaceKind::OddAsphere ? "i" : "2i", s.conic,
                          s.radiusMm == 0.0 ? ", flat base" : "",
                          optics::hasAxiconTerm(s) ? "; rho^1 term (a cone): left out of the paraxial values" : "");
        else
            std::snprintf(text, sizeof(text), "surface %zu: even asphere, r^2 .. r^16, conic %.6g%s", i + 1, s.conic,
                          s.radiusMm == 0.0 ? ", flat base" : "");
        lines.push_back(text);
    }
    return lines;
}

void printInfo(const optics::Lens& lens, bool json) {
    const optics::ParaxialResult p = optics::analyseParaxial(lens);
    const std::vector<std::string> aspheres = asphereLines(lens);
    const size_t ghosts = optics::enumerateGhosts(lens).size();
    const int stop = lens.stopIndex();
    if (json) {
        nlohmann::ordered_json j;
        j["name"] = lens.name;
        j["source"] = lens.source;
        j["surfaces"] = lens.refractingSurfaceCount();
        j["surfaces_total"] = lens.surfaces.size();
        j["stop_index"] = stop;
        j["efl_mm"] = p.eflMm;
        j["bfl_mm"] = p.bflMm;
        j["fnumber"] = p.fNumber;
        j["working_fnumber"] = p.workingFNumber;
        j["nominal_fnumber"] = lens.nominalFNumber;
        j["front_principal_plane_mm"] = p.frontPrincipalFromFirstVertexMm;
        j["rear_principal_plane_mm"] = p.rearPrincipalFromLastVertexMm;
        j["entrance_pupil_position_mm"] = p.entrancePupilFromFirstVertexMm;
        j["entrance_pupil_diameter_mm"] = p.entrancePupilDiameterMm;
        j["exit_pupil_position_mm"] = p.exitPupilFromLastVertexMm;
        j["exit_pupil_diameter_mm"] = p.exitPupilDiameterMm;
        j["sensor_mm"] = {lens.sensorWidthMm, lens.sensorHeightMm};
        j["sensor_distance_mm"] = lens.sensorGapMm();
        j["sensor_at_focus"] = !lens.sensorDistanceMm.has_value();
        j["field_of_view_diagonal_deg"] = p.fieldOfViewDiagonalDeg;
        j["total_track_mm"] = p.totalTrackMm;
        j["has_dispersion"] = lens.hasDispersionData();
        j["ghosts"] = ghosts;
        j["aspheric_surfaces"] = aspheres.size();
        j["aspheres"] = aspheres;
        j["notes"] = lens.notes;
        std::printf("%s\n", j.dump(2).c_str());
        return;
    }
    std::printf("name:            %s\n", lens.name.c_str());
    if (!lens.source.empty()) std::printf("source:          %s\n", lens.source.c_str());
    std::printf("surfaces:        %d refracting + %s (%zu in all)\n", lens.refractingSurfaceCount(),
                stop >= 0 ? "stop" : "no stop", lens.surfaces.size());
    if (stop >= 0) std::printf("stop:            surface %d (index %d), semi-aperture %.4g mm\n", stop + 1, stop,
                               lens.surfaces[static_cast<size_t>(stop)].semiApertureMm);
    std::printf("EFL:             %.4f mm\n", p.eflMm);
    std::printf("BFL:             %.4f mm (paraxial focus behind the last vertex)\n", p.bflMm);
    std::printf("sensor:          %.4g x %.4g mm at %.4f mm behind the last vertex (%s)\n", lens.sensorWidthMm,
                lens.sensorHeightMm, lens.sensorGapMm(), lens.sensorDistanceMm ? "from the file" : "paraxial focus");
    std::printf("f-number:        %.3f paraxial (EFL / entrance pupil)", p.fNumber);
    if (lens.nominalFNumber > 0.0) std::printf(", nominal %.3g", lens.nominalFNumber);
    std::printf("\nprincipal:       front %.4f mm from the first vertex, rear %.4f mm from the last vertex\n",
                p.frontPrincipalFromFirstVertexMm, p.rearPrincipalFromLastVertexMm);
    std::printf("entrance pupil:  diameter %.4f mm at %.4f mm from the first vertex\n", p.entrancePupilDiameterMm,
                p.entrancePupilFromFirstVertexMm);
    std::printf("exit pupil:      diameter %.4f mm at %.4f mm from the last vertex\n", p.exitPupilDiameterMm,
                p.exitPupilFromLastVertexMm);
    std::printf("field of view:   %.2f deg diagonal (paraxial, rectilinear)\n", p.fieldOfViewDiagonalDeg);
    std::printf("dispersion:      %s\n", lens.hasDispersionData() ? "yes (Cauchy fit from nd, Vd)" : "no (constant nd)");
    std::printf("ghosts:          %zu two-bounce paths\n", ghosts);
    for (const std::string& line : aspheres) std::printf("asphere:         %s\n", line.c_str());
    for (const std::string& note : lens.notes) std::printf("note:            %s\n", note.c_str());
}

void registerDraw(CLI::App* lens) {
    struct DrawArgs {
        LensArgs lens;
        std::string out, ghost;
        double fieldDeg = 0.0;
        int width = 1600;
    };
    auto a = std::make_shared<DrawArgs>();
    CLI::App* cmd = lens->add_subcommand("draw", "Cross-section to scale with ray fans (SVG or PNG)");
    addLensArgs(cmd, a->lens);
    cmd->add_option("--out", a->out, "Output .svg or .png")->required();
    cmd->add_option("--ghost", a->ghost, "Also draw this ghost's path: A,B (1-based surface numbers)");
    cmd->add_option("--field-deg", a->fieldDeg, "Field angle of the off-axis fan (default: half the field, at most 30)");
    cmd->add_option("--width", a->width, "PNG width in pixels")->check(CLI::Range(64, 16384));
    cmd->callback([a] {
        const std::string ext = std::filesystem::path(a->out).extension().string();
        if (ext != ".svg" && ext != ".png") throwUserError(a->out + ": the output must be .svg or .png");
        if (!(std::abs(a->fieldDeg) < 89.0)) throwUserError("--field-deg must be below 89 degrees");
        const optics::Lens lens = optics::readLens(a->lens.file, {a->lens.config});
        optics::DrawSettings s;
        s.fieldDeg = a->fieldDeg;
        if (!a->ghost.empty()) s.ghost = optics::parseGhost(lens, a->ghost);
        const optics::LensDrawing d = optics::drawLens(lens, s);
        if (ext == ".svg") {
            const std::string tmp = a->out + ".tmp";
            {
                std::ofstream out(tmp);
                out << optics::drawingToSvg(d, lens.name);
                if (!out) throwUserError(a->out + ": cannot write");
            }
            std::filesystem::rename(tmp, a->out);
        } else {
            int height = 0;
            const std::vector<std::uint8_t> rgba = optics::rasteriseDrawing(d, a->width, height);
            writePng(a->out, a->width, height, rgba);
        }
        std::printf("wrote %s\n", a->out.c_str());
    });
}

void printCatalogue(const std::string& folder, bool json) {
    const std::vector<optics::CatalogueEntry> entries = optics::readLensCatalogue(folder);
    if (json) {
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        for (const optics::CatalogueEntry& e : entries) {
            nlohmann::ordered_json j;
            j["file"] = e.path;
            if (e.ok()) {
                j["name"] = e.name;
                j["efl_mm"] = e.eflMm;
                j["fnumber"] = e.fNumber;
                j["surfaces"] = e.surfaces;
                j["aspheric_surfaces"] = e.asphericSurfaces;
                j["ghosts"] = e.ghosts;
            } else {
                j["error"] = e.error;
            }
            rows.push_back(j);
        }
        std::printf("%s\n", rows.dump(2).c_str());
        return;
    }
    size_t nameWidth = 4, fileWidth = 4, refused = 0;
    for (const optics::CatalogueEntry& e : entries) {
        nameWidth = std::max(nameWidth, std::min<size_t>(e.name.size(), 48));
        fileWidth = std::max(fileWidth, e.path.size());
    }
    std::printf("%-*s  %-*s %10s %7s %8s %9s %6s\n", int(nameWidth), "name", int(fileWidth), "file", "EFL_mm", "f/#",
                "surfaces", "aspheres", "ghosts");
    for (const optics::CatalogueEntry& e : entries) {
        if (!e.ok()) {
            ++refused;
            continue;
        }
        std::printf("%-*.*s  %-*s %10.3f %7.2f %8d %9d %6d\n", int(nameWidth), int(nameWidth), e.name.c_str(),
                    int(fileWidth), e.path.c_str(), e.eflMm, e.fNumber, e.surfaces, e.asphericSurfaces, e.ghosts);
    }
    if (refused > 0) {
        std::printf("\nrefused (%zu):\n", refused);
        for (const optics::CatalogueEntry& e : entries)
            if (!e.ok()) std::printf("  %s\n", e.error.c_str());
    }
    std::printf("%zu lens files, %zu read, %zu refused\n", entries.size(), entries.size() - refused, refused);
}

} // namespace

void registerLensCommands(CLI::App& app) {
    CLI::App* lens = app.add_subcommand("lens", "Lens prescriptions: info, draw, convert, list");
    lens->require_subcommand(1);

    auto info = std::make_shared<LensArgs>();
    auto json = std::make_shared<bool>(false);
    CLI::App* infoCmd = lens->add_subcommand("info", "Paraxial data, stop, pupils and ghost count of a lens");
    addLensArgs(infoCmd, *info);
    infoCmd->add_flag("--json", *json, "Print one JSON object");
    infoCmd->callback([info, json] { printInfo(optics::readLens(info->file, {info->config}), *json); });

    auto conv = std::make_shared<LensArgs>();
    auto out = std::make_shared<std::string>();
    CLI::App* convCmd = lens->add_subcommand("convert", "Convert any supported lens file to the native .lens format");
    addLensArgs(convCmd, *conv);
    convCmd->add_option("out", *out, "Output .lens file")->required();
    convCmd->callback([conv, out] {
        if (std::filesystem::path(*out).extension() != ".lens") throwUserError(*out + ": the output must be a .lens file");
        const optics::Lens lens = optics::readLens(conv->file, {conv->config});
        optics::writeLensNative(lens, *out);
        std::printf("wrote %s (%d surfaces, EFL %.4f mm)\n", out->c_str(), lens.refractingSurfaceCount(),
                    optics::analyseParaxial(lens).eflMm);
    });

    registerDraw(lens);

    auto listDir = std::make_shared<std::string>();
    auto listJson = std::make_shared<bool>(false);
    CLI::App* listCmd = lens->add_subcommand("list", "Every lens file under a folder: name, EFL, f-number, surfaces, "
                                                     "aspheres, ghosts, sorted by focal length (refused files last)");
    listCmd->add_option("folder", *listDir, "Folder to read (recursively)")->required();
    listCmd->add_flag("--json", *listJson, "Print one JSON array");
    listCmd->callback([listDir, listJson] { printCatalogue(*listDir, *listJson); });

}

} // namespace fl::app
