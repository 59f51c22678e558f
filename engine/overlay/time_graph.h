#pragma once
// A rolling graph of GPU times: the last N frames of a few named series (frame total and each pass), drawn
// as stacked bars so the top of each bar is the frame's time, with a scale line and a legend.

#include "overlay/overlay.h"

#include <deque>
#include <string>
#include <vector>

namespace fl::overlay {

class TimeGraph {
public:
    explicit TimeGraph(size_t frames = 120) : capacity_(frames) {}
    // One frame's times per pass (name, milliseconds) in drawing order; a pass not seen before gets a colour.
    void push(const std::vector<std::pair<std::string, double>>& passesMs);
    size_t frames() const { return history_.size(); }
    // The largest frame total in the history (ms).
    double peakMs() const;
    void draw(OverlayBuilder& ov, float x, float y, float w, float h) const;

private:
    size_t capacity_;
    std::vector<std::string> names_;                  // every pass seen, in first-seen order
    std::deque<std::vector<double>> history_;         // per frame: ms per entry of names_
};

} // namespace fl::overlay
