#pragma once
// The most a user's file may ask for. Every count read from a file (lens, IES, glTF, image header,
// script) is checked against the maximum here and, where the file has to hold that many values,
// against what the file still holds, before anything is allocated: a file cannot make the program write
// past a buffer, and the most it can make it allocate is bounded by these maxima (the largest, an image
// at kMaxImagePixels read as float RGBA, is 1 GiB). Exceeding a maximum is a UserError
// "file:line: what" (exit 1). The README's file-format section lists the same numbers; change both
// together.

#include "core/error.h"

#include <cstdint>
#include <string>

namespace fl::limits {

// Text files (lens, IES, capture script, JSON): read whole into memory.
inline constexpr uint64_t kMaxTextFileBytes = 64ull << 20;

// Lenses. The longest photographic designs have about 40 surfaces (zooms with many groups); 128
// leaves room.
inline constexpr uint64_t kMaxLensSurfaces = 128;
// Ghosts are ordered pairs of reflecting surfaces (b < a), so a lens has at most n (n - 1) / 2 of
// them.
inline constexpr uint64_t kMaxGhosts = kMaxLensSurfaces * (kMaxLensSurfaces - 1) / 2;
inline constexpr uint64_t kMaxCoatingLayers = 64;         // layers of one multilayer coating
inline constexpr uint64_t kMaxZemaxConfigurations = 1000; // MNUM

// IES LM-63: measured files use at most a few hundred angles per axis (0.5 degree steps: 361, 721).
inline constexpr uint64_t kMaxIesAnglesPerAxis = 3601; // 0.05 degree steps over 180 degrees
inline constexpr uint64_t kMaxIesCandelaValues =
    2000000; // vertical x horizontal (16 MB of doubles)
inline constexpr uint64_t kMaxIesTiltAngles = 3601;
// A candela value times the multiplier and the ballast factor: the brightest searchlights reach about 1e9 cd;
// beyond 1e12 a value is a mistake (and overflows the float table the GPU samples).
inline constexpr double kMaxIesCandela = 1e12;

// glTF: elements of one accessor (a vertex attribute or an index list) and of its sparse
// substitution.
inline constexpr uint64_t kMaxGltfAccessorCount = 1ull << 24; // 16.8 million vertices or indices

// Images (PNG apertures and textures, HDR and EXR environments, EXR files read back).
inline constexpr uint64_t kMaxImageDimension = 16384;           // width or height in pixels
inline constexpr uint64_t kMaxImagePixels = 8192ull * 8192ull; // all EXR layers together too: 1 GiB as float RGBA
inline constexpr uint64_t kMaxExrLayers = 16;

// Throws "file:line: <what> is N, more than the maximum M" when value > maximum.
inline void checkAtMost(const std::string& file, int line, const std::string& what, uint64_t value,
                        uint64_t maximum) {
    if (value > maximum)
        throwUserError(file, line,
                       what + " is " + std::to_string(value) + ", more than the maximum " +
                           std::to_string(maximum) + " (see the README, file formats)");
}

// Image dimensions from a header, checked before the pixels are decoded.
inline void checkImageSize(const std::string& file, int64_t width, int64_t height) {
    if (width <= 0 || height <= 0)
        throwUserError(file, 0,
                       "image size " + std::to_string(width) + " x " + std::to_string(height) +
                           " is empty or negative");
    checkAtMost(file, 0, "image width", uint64_t(width), kMaxImageDimension);
    checkAtMost(file, 0, "image height", uint64_t(height), kMaxImageDimension);
    checkAtMost(file, 0, "image pixel count", uint64_t(width) * uint64_t(height), kMaxImagePixels);
}

} // namespace fl::limits
