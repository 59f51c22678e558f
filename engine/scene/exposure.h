#pragma once
// Physical camera exposure, following Google Filament's documentation ("Physically based rendering in
// Filament", section Physically based camera): EV100 = log2(N^2 / t * 100 / S) and the saturation-based
// exposure 1 / (1.2 * 2^EV100) (q = 0.65, lens vignetting 0.65 folded into the 1.2 factor).

namespace fl::scene {

struct PhysicalCamera {
    float fNumber = 16.0f;          // N (aperture)
    float shutterSeconds = 1.0f / 125.0f;
    float iso = 100.0f;             // S
};

// Exposure value at ISO 100.
float ev100FromCamera(const PhysicalCamera& camera);
// Scale from luminance (cd/m^2) to the [0,1] range before tone mapping.
float exposureFromEv100(float ev100);
inline float exposureFromCamera(const PhysicalCamera& camera) {
    return exposureFromEv100(ev100FromCamera(camera));
}

} // namespace fl::scene
