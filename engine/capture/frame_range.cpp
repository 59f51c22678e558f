#include "capture/frame_range.h"

#include "core/error.h"
#include "core/text_file.h"

#include <algorithm>

namespace fl {

FrameRange parseFrameRange(const std::string& text, int frameCount) {
    if (text.empty())
        return {0, frameCount - 1};
    long a = 0, b = 0;
    size_t dash = text.find('-');
    bool ok = dash != std::string::npos && parseInt(text.substr(0, dash), a) && parseInt(text.substr(dash + 1), b);
    if (!ok || a < 0 || b < a || b >= frameCount)
        throwUserError("--frames '" + text + "': expected A-B with 0 <= A <= B < " + std::to_string(frameCount));
    return {int(a), int(b)};
}

void parsePart(const std::string& text, int& part, int& parts) {
    long i = 0, n = 0;
    size_t slash = text.find('/');
    bool ok = slash != std::string::npos && parseInt(text.substr(0, slash), i) &&
              parseInt(text.substr(slash + 1), n);
    if (!ok || n < 1 || n > 1000000 || i < 0 || i >= n)
        throwUserError("--part '" + text + "': expected I/N with 0 <= I < N (part I of N, from 0)");
    part = int(i);
    parts = int(n);
}

FrameRange splitFrames(const FrameRange& all, int part, int parts) {
    const int frames = all.count(), base = frames / parts, extra = frames % parts;
    const int first = all.first + part * base + std::min(part, extra);
    return {first, first + base + (part < extra ? 1 : 0) - 1};
}

} // namespace fl
