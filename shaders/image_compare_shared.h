// The viewer's comparison with a reference image (engine/render/image_compare.h), shared by C++ and GLSL.
#ifndef FLARELAB_IMAGE_COMPARE_SHARED_H
#define FLARELAB_IMAGE_COMPARE_SHARED_H
#include "shared.h"
#ifdef __cplusplus
namespace fl::gpu {
#endif

#define FL_COMPARE_OFF 0
#define FL_COMPARE_SIDE_BY_SIDE 1 // the frame (left) and the reference (right), each at half size
#define FL_COMPARE_WIPE 2         // the frame left of the split, the reference right of it
#define FL_COMPARE_DIFFERENCE 3   // false colour of the relative error, black = equal

struct ComparePush {
    vec4 params;      // x: mode, y: wipe split x (pixels), z: relative error at the top of the scale, w: floor
    vec4 legendRect;  // x, y, w, h in pixels: the colour bar of the difference mode (w = 0: none)
    vec4 frameSize;   // xy: frame size in pixels
};
FL_CHECK_SIZE(ComparePush, 48);

#ifdef __cplusplus
} // namespace fl::gpu
#endif
#endif
