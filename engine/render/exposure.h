#pragma once
// Physical camera exposure (conventions of Filament's documentation, see NOTES-shading.md):
// EV100 = log2(N^2 / t * 100 / S), exposure = 1 / (1.2 * 2^EV100).

namespace fl::render {

struct CameraExposure {
    double fNumber = 16.0;
    double shutterSeconds = 1.0 / 125.0;
    double iso = 100.0;
    bool hasEv100Override = false;
    double ev100Override = 15.0;
};

double ev100(const CameraExposure& exposure);
double exposureFromEv100(double ev100);

} // namespace fl::render
