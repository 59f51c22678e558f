// GPU structs of the lens-flare ghosts (engine/flare), shared by C++ and GLSL. Same rules as shared.h:
// members in whole 16-byte groups (a vec4 or uvec4, or a vec2 and two 32-bit scalars, or four scalars), so
// std140, std430 and C++ agree without padding; sizes checked on the C++ side. Named scalars rather than a
// vector's components where the components mean unrelated things.
// Lens space: mm, z along the optical axis toward the sensor, first vertex at z = 0 (optics/lens.h).
#ifndef FLARELAB_FLARE_SHARED_H
#define FLARELAB_FLARE_SHARED_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#include <cstdint>
namespace fl::gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using vec2 = glm::vec2;
using uint = uint32_t;
#ifndef FL_CHECK_SIZE
#define FL_CHECK_SIZE(T, bytes) static_assert(sizeof(T) == (bytes), #T " size differs from the GLSL layout")
#endif
#else
#ifndef FL_CHECK_SIZE
#define FL_CHECK_SIZE(T, bytes)
#endif
#endif

#define FL_FLARE_MAX_WAVELENGTHS 16
#define FL_FLARE_MAX_SURFACES 128
#define FL_FLARE_GRID_SIZES 6      // entries of FlareLensHeader.gridN
#define FL_FLARE_REFLECTANCE_SAMPLES 128 // per (wavelength, surface, side): R at cos = j / (samples - 1)
// The reflectance table as half floats in a uniform buffer of this many uvec4 (64 KiB, 32768 entries) where it
// fits and the device binds that much (flare_common.h kReflectanceHalf); else the float storage buffer.
#define FL_FLARE_REFLECTANCE_HALF_VEC4 4096
#define FL_FLARE_GROUP 64
// The fine vertices in blocks of this many: the allocation writes the item holding each block's first vertex,
// from which the trace, area and splat passes find a vertex's item by a step or two (flare_common.h
// flareItemOfVertex) instead of a binary search over every item.
#define FL_FLARE_BLOCK_VERTICES 64u
#define FL_FLARE_APERTURE_DOMAIN 1.25 // the aperture SDF texture covers [-1.25, 1.25]^2 stop radii
// The splat pass's sums: for each wavelength a plane of pixels, each a 64-bit fixed-point pair of uints
// (lo: fraction * 2^32, hi: whole part) of g * FL_FLARE_SPLAT_SCALE, g the pixel's irradiance ratio (the
// resolve weights the planes by rgbWeight and sunScale): range 2^32 / 256 = 1.7e7, resolution 2^-40 = 9e-13.
#define FL_FLARE_SPLAT_WORDS 2u
#define FL_FLARE_SPLAT_SCALE 256.0
// Resolution by need: a ghost is splatted at level l, pixels 2^l target pixels wide, the coarsest level at
// which it still spans FlareFrame.levelSpanPx pixels (0: every ghost at level 0); the resolve interpolates each
// level bilinearly into the target. Level l is ceil(W / 2^l) x ceil(H / 2^l) pixels; the levels follow each
// other in the buffer, each holding its K wavelength planes.
#define FL_FLARE_SPLAT_LEVELS 4u
// The sun's disc in the splat (docs/FLARE.md): a ghost images the disc as an ellipse, the disc of directions
// mapped by how the ghost's light moves on the sensor as the light's direction turns: radially from its
// centroid traced again with the light turned away from the axis in the coarse pass (the middle wavelength at
// every other vertex each way of the estimating grid, FL_FLARE_TURNED_SIDE(G) x that a ghost after all the
// wavelengths' grids), tangentially from the lens's rotational symmetry (FlareGhostPlan.disc). Where the ellipse's longer half-axis reaches half the ghost's size on the sensor
// (FL_FLARE_DISC_WHOLE_SPAN) every triangle lands as the ellipse; else the triangles land as they are and the
// cut edges take the ellipse's profile across them (the fraction of it on one side of a line), and triangles
// shorter than FL_FLARE_DISC_SMALL_EDGE of its shorter half-axis, or on an edge whose ramp would span more than
// FL_FLARE_DISC_WIDE_RAMP (relative radius or stop radii), still land as the ellipse. Below
// FL_FLARE_DISC_MIN_PX pixels of its level the disc is a point.
// Vertices a side of the turned light's grid: the even ones of a grid of n (n a side).
#define FL_FLARE_TURNED_SIDE(n) (((n) + 1u) / 2u)
#define FL_FLARE_DISC_WHOLE_SPAN 0.5
#define FL_FLARE_DISC_SMALL_EDGE 0.25
#define FL_FLARE_DISC_MIN_PX 0.25
#define FL_FLARE_DISC_WIDE_RAMP 0.1
// The longest half-axis the splat draws, in pixels of the ghost's level (a longer ellipse is shrunk to it, so a
// triangle's work stays bounded; the plan's levels reach 8 target pixels a pixel, so 384 target pixels).
#define FL_FLARE_DISC_MAX_PX 48.0
#define FL_FLARE_LEVEL_SIZE(n, l) (((n) + (1u << (l)) - 1u) >> (l))

#define FL_SURFACE_SPHERICAL 0
#define FL_SURFACE_FLAT 1
#define FL_SURFACE_ASPHERE 2
#define FL_SURFACE_STOP 3
// Terms of an extended (XASPHERE) or extended odd (XOSPHERE) asphere a surface holds (optics kMaxExtendedTerms).
#define FL_SURFACE_MAX_TERMS 32

// Debug views (FlareFrame.view).
#define FL_FLARE_VIEW_BEAUTY 0   // physical light (also `flare` and `ghost:A,B`, which differ in what is drawn)
#define FL_FLARE_VIEW_RELDIST 1
#define FL_FLARE_VIEW_AREA 2
#define FL_FLARE_VIEW_APERTURE 3
#define FL_FLARE_VIEW_GRID 4

struct FlareSurface {
    vec4 geometry;   // x: vertex z, y: curvature (1/mm), z: conic, w: clear semi-aperture (stop: opening radius)
    vec4 asphere0;   // coefficients of r^2, r^4, r^6, r^8
    vec4 asphere1;   // r^10 .. r^16
    vec4 kind;       // x: FL_SURFACE_*, y: 1 when coated (a refraction between equal media still counts),
                     // z: 1 / clear semi-aperture (1/mm; the stop's opening), w: 1 / curvature (mm; 0 when flat)
    // FL_SURFACE_ASPHERE only, added to the even polynomial: sum A_i x^i, x = rho (odd) or rho^2 (even),
    // rho = r / R with R the upload's normalisation radius (the clear aperture's, so rho^i stays in float range).
    vec4 extended;   // x: 1 / R (1/mm), y: term count (0: none), z: 1 odd powers of rho, 2 even powers
    vec4 terms[FL_SURFACE_MAX_TERMS / 4]; // A_1 .. A_32 (mm); zero past the count
};
FL_CHECK_SIZE(FlareSurface, 64 + 16 + 16 * (FL_SURFACE_MAX_TERMS / 4));

struct FlareLensHeader {
    uvec4 counts;            // x: surfaces, y: ghosts, z: wavelengths, w: stop index (0xffffffff: none)
    float sensorZ;           // the sensor plane's z (mm)
    float sensorWidthMm, sensorHeightMm;
    float entranceZ;         // the entrance plane's z, where every ray starts (mm)
    vec4 entrance;           // x: half size of the full entrance box (mm), y: max irradiance scale (fold clamp)
    uvec4 gridN[2];          // the grid sizes a ghost may get (0: unused)
    vec4 wavelengthNm[FL_FLARE_MAX_WAVELENGTHS / 4];
    vec4 rgbWeight[FL_FLARE_MAX_WAVELENGTHS]; // spectralRgbWeights of the wavelengths (sum (1,1,1))
};
FL_CHECK_SIZE(FlareLensHeader, 16 * 5 + 16 * 4 + 16 * 16);

struct FlareGhost {
    uvec4 ids;               // x: a, y: b (indices into the surfaces), z: 1 when it crosses the stop thrice
    vec4 image;              // x: how far its image moves on the sensor per radian of the light's direction (mm)
                             // near the axis, optics::ghostImageShiftMmPerRad: the sun's disc where the coarse
                             // pass finds no centroid at a turned direction
};
FL_CHECK_SIZE(FlareGhost, 32);

// Per frame, written with vkCmdUpdateBuffer at the start of the flare pass.
struct FlareFrame {
    vec4 lightDirection;     // xyz: direction the sun's light travels, lens space (unit); w: its z (cos)
    vec4 fullBox;            // entrance box every ray reaching the front aperture starts in: x0, y0, x1, y1
    vec4 sunScale;           // rgb: value of a unit irradiance ratio in the target (1 for sensor images)
    vec2 ndcPerSensorMm;     // NDC per sensor mm (x flips: photograph orientation)
    float reldistSoftness;   // the clear apertures' edge softness (relative radius)
    float apertureSoftness;  // the stop's edge softness (SDF units)
    uint pilotGrid;          // the pilot round's grid over the full entrance box (the coarse grids' size)
    uint fixedGrid;          // every ghost's fine grid (0: adaptive)
    uint cullingOn;          // 1: ghosts below cullThreshold are culled
    uint view;               // FL_FLARE_VIEW_*
    float cullThreshold;     // display units
    uint vertexCapacity;     // fine vertices the vertex buffer holds
    uint boxFromCoarse;      // 1: the fine box from the estimating round's passing rays
    float levelSpanPx;       // the smallest span in pixels of a ghost at a coarser splat level (0: off)
    uint soloGhost;          // the one ghost drawn (0xffffffff: all)
    uint maxAdaptiveGrid;
    uint sunActive;          // 0: nothing is traced (the allocation empties the dispatches and draws)
    uint minAdaptiveGrid;    // (a ghost few pixels wide may still get less)
    vec2 targetPx;           // the target's size (pixels)
    float pixelAreaMm2;      // sensor area of one target pixel
    float sunRadiusRad;      // angular radius of the sun's disc (0: a point)
    uint estimateGrid;       // the estimating round's grid over each pilot box (<= pilotGrid)
    uint unused1;
    // One path for every wavelength of a ghost whose dispersion is this small (FlareConfig::sharedPathPx,
    // sharedPathCells): the largest move of a ray's landing between a wavelength and the middle one, in pixels
    // of the ghost's splat level (0: off), and the mean move of the grid quads' corners over the quads' size.
    float sharedPathPx;
    float sharedPathCells;
    uint sharedPathFolds;    // 1: a bundle that folds may go on one path too (FlareConfig::sharedPathFolds)
    // Grids by need at the cuts (FlareConfig::cutLossBudget): the share of a ghost's energy its fine grid may
    // be predicted to misplace at the cuts (0: off), and the finest grid that may be raised to.
    float cutLossBudget;
    uint cutGridMax;
    float cutFrameBudget;    // and the share of the drawn flare's energy that misplaced light must exceed
    // One path only where each wavelength's rays pass over the middle one's area to within this share on the
    // estimating grid (FlareConfig::sharedPathArea).
    float sharedPathArea;
    // 1: a kept plan's fine boxes move with the sun (FlareConfig::shiftPlanBoxes): each ghost's box with its
    // passing rays' centroid, turned with the light's azimuth and moved by its measured rate along the light's
    // tangent (FlareGhostPlan.extent.yz, flare_plan.comp estimate) since the plan (planTan.xy); a new plan
    // measures that rate against the plan before it (planTan.zw).
    uint shiftPlanBoxes;
    uint previousPlan;       // 1: planTan.zw is the tangent of a plan made before this one (its centroids in
                             // FlareGhostPlan.extent.z)
    // Centre sampling in the splat (flare_splat.comp, FlareConfig::centreSampling, centreCellPx; the largest
    // float when off): a ghost whose fine-grid cells are at least this many pixels of its splat level across (its size over the grid's cells) and whose bundle
    // does not fold lights each pixel by the irradiance at the pixel's centre; the others (small, focused or
    // folded bundles, where a triangle may be narrower than a pixel) clip each triangle to its pixels exactly.
    float centreCellPx;
    vec4 planTan;            // the light's tangent (xy / z): xy of the plan the fine boxes are from, zw of the
                             // plan before it
};
FL_CHECK_SIZE(FlareFrame, 12 * 16);

// One traced grid vertex.
struct FlareVertex {
    vec4 sensor;             // xy: sensor position (mm), z: max relative radius, w: 1 valid, 0 missed / TIR
    vec4 stopA;              // stop coordinates (position / stop radius) at crossing 1 (xy) and 2 (zw)
    vec4 stopB;              // xy: crossing 3; z: throughput (R and T product); w: worst aperture SDF
};
FL_CHECK_SIZE(FlareVertex, 48);

// Written by the area pass for each FlareVertex (a separate buffer: no read-write race). The vertex at grid
// (i, j) owns the quad (i..i+1, j..j+1) and its two triangles, (i,j)(i+1,j)(i,j+1) and (i+1,j)(i+1,j+1)(i,j+1),
// the ones the raster pass draws.
struct FlareAreaOut {
    vec4 value;              // x, y: irradiance scale of the quad's two triangles (entrance area * cos over the
                             // exact sensor area, clamped where the bundle folds to a line); z: 0; w: 1 where
                             // the orientations of the quads around the vertex mix (a fold)
};
FL_CHECK_SIZE(FlareAreaOut, 16);

// A (ghost, wavelength) grid of the fine pass (a ghost on one path: its middle wavelength's, for all of them).
struct FlareItem {
    uvec4 ids;               // x: ghost, y: wavelength, z: grid N, w: first vertex
    vec4 box;                // entrance box x0, y0, x1, y1
};
FL_CHECK_SIZE(FlareItem, 32);

struct FlareGhostPlan {
    uvec4 grid;              // x: N, y: first vertex (wavelength 0), z: 1 drawn / 0 culled, w: fold count
    vec4 box;                // entrance box of the fine grid
    vec4 stats;              // x: energy estimate (mm^2, all wavelengths), y: peak irradiance ratio,
                             // z: area-scale variation (coefficient of variation), w: peak in display units
    uvec4 misc;              // x: vertices drawn per wavelength (6 (n - 1)^2), y: 1 when the sun's disc is splatted
                             // whole per triangle (FL_FLARE_DISC_*), z: 1 when the grid was lowered to fit,
                             // w: splat level (FL_FLARE_SPLAT_LEVELS)
    vec4 disc;               // the sun's disc as the ghost images it, in target pixels (level 0): the ellipse's
                             // covariance x: xx, y: xy, z: yy (half-axes the square roots of its eigenvalues),
                             // w: the ghost's size (target pixels; the scale of its stop image); all 0 for a
                             // point sun
    vec4 extent;             // x: the ghost's size in target pixels (the larger side of its passing rays' sensor
                             // box; 0: none passed), y: da / d|t|, how fast the radial coordinate a of its
                             // passing rays' centroid on the entrance plane moves with the light's tangent t
                             // (mm; from the last two plans, 0 unknown), z: a at this plan, w: 0
    vec4 pilotBox;           // the last pilot round's box (flare_plan.comp mode 0), kept for plans that reuse it
    uvec4 paths;             // x: the wavelength grids traced, K or 1 (the middle wavelength's path carries every
                             // wavelength's throughput: FlareFrame.sharedPathPx, flare_common.h spectral[]), y: 1
                             // when extent.z holds its centroid's radial coordinate, zw: 0
    vec4 dispersion;         // from the estimating round: x the largest move of a ray's landing between a
                             // wavelength and the middle one (pixels of the splat level), y the throughput-weighted
                             // mean move of the grid quads' corners between them over the quads' size, z the
                             // share of its energy the fine grid is predicted to misplace at the cuts, w the
                             // grid before that need (flare_plan.comp cutMisplaced, flare_alloc.comp)
};
FL_CHECK_SIZE(FlareGhostPlan, 144);

struct FlareCounters {
    uvec4 counts;            // x: items, y: vertices, z: ghosts drawn, w: ghosts culled
    uvec4 dispatch;          // xyz: workgroups of the area and splat passes over every vertex (vkCmdDispatchIndirect)
    // The fine trace in two dispatches: the one-path ghosts' vertices (first in the buffer, their trace carries
    // every wavelength's throughput: flare_trace.comp's kSpectral pipeline), then the others'.
    uvec4 dispatchOnePath;   // xyz: workgroups over vertices [0, ranges.x)
    uvec4 dispatchRest;      // xyz: workgroups over vertices [ranges.x, counts.y)
    uvec4 ranges;            // x: vertices of the one-path ghosts, yzw: 0
    uvec4 misc;              // x: grids lowered to fit the vertex capacity, y: folds, z: bit l set when a drawn
                             // ghost is splatted at level l, w: 0
    vec4 cull;               // x: cut level (display units), y: sum of the culled ghosts' peaks
};
FL_CHECK_SIZE(FlareCounters, 112);

struct FlarePush {
    uvec4 args;              // compute: x mode (0 coarse, 1 fine); draw: x ghost index
};
FL_CHECK_SIZE(FlarePush, 16);

#ifdef __cplusplus
} // namespace fl::gpu
#endif

#endif
