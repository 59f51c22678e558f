#pragma once
// Frame ranges of a capture script and their split into parts, one per machine of a render farm
// (scripts/slurm_capture.sh runs part SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT). No Vulkan here.

#include <string>

namespace fl {

struct FrameRange {
    int first = 0, last = -1; // inclusive; empty when last < first
    bool empty() const { return last < first; }
    int count() const { return empty() ? 0 : last - first + 1; }
};

// "A-B" with 0 <= A <= B < frameCount; "" is every frame. A mistake throws a user error naming --frames.
FrameRange parseFrameRange(const std::string& text, int frameCount);
// "I/N" with 0 <= I < N: part I of N. A mistake throws a user error naming --part.
void parsePart(const std::string& text, int& part, int& parts);
// Part `part` of `parts` (0-based) of `all`: contiguous, in frame order, together covering `all` once; sizes
// differ by at most one frame (the first parts take the extra ones); empty when there are more parts than
// frames and this one gets none.
FrameRange splitFrames(const FrameRange& all, int part, int parts);

} // namespace fl
