#include "overlay/time_graph.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fl::overlay {
namespace {

glm::vec4 seriesColor(size_t i) {
    static const glm::vec4 colors[] = {{0.35f, 0.6f, 1.0f, 0.9f},  {1.0f, 0.55f, 0.2f, 0.9f}, {0.4f, 0.9f, 0.4f, 0.9f},
                                       {0.95f, 0.3f, 0.35f, 0.9f}, {0.8f, 0.5f, 1.0f, 0.9f}, {1.0f, 0.9f, 0.3f, 0.9f},
                                       {0.3f, 0.9f, 0.9f, 0.9f},   {0.9f, 0.9f, 0.9f, 0.9f}};
    return colors[i % std::size(colors)];
}

} // namespace

void TimeGraph::push(const std::vector<std::pair<std::string, double>>& passesMs) {
    std::vector<double> row(names_.size(), 0.0);
    for (const auto& [name, ms] : passesMs) {
        auto it = std::find(names_.begin(), names_.end(), name);
        if (it == names_.end()) {
            names_.push_back(name);
            row.push_back(0.0);
            it = names_.end() - 1;
        }
        row[size_t(it - names_.begin())] += ms;
    }
    history_.push_back(std::move(row));
    while (history_.size() > capacity_)
        history_.pop_front();
}

double TimeGraph::peakMs() const {
    double peak = 0.0;
    for (const std::vector<double>& row : history_) {
        double total = 0.0;
        for (double v : row)
            total += v;
        peak = std::max(peak, total);
    }
    return peak;
}

void TimeGraph::draw(OverlayBuilder& ov, float x, float y, float w, float h) const {
    ov.rect(x, y, w, h, glm::vec4(0.0f, 0.0f, 0.0f, 0.6f));
    // The scale: the next "nice" value (1, 2, 5 x 10^k ms) above the peak.
    const double peak = std::max(peakMs(), 1e-3);
    double scale = std::pow(10.0, std::floor(std::log10(peak)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * scale >= peak) {
            scale *= m;
            break;
        }
    const float barW = w / float(capacity_);
    for (size_t f = 0; f < history_.size(); ++f) {
        float bottom = y + h;
        const float bx = x + w - float(history_.size() - f) * barW;
        for (size_t s = 0; s < history_[f].size(); ++s) {
            const float bh = float(history_[f][s] / scale) * h;
            if (bh <= 0.0f)
                continue;
            ov.rect(bx, bottom - bh, std::max(barW, 1.0f), bh, seriesColor(s));
            bottom -= bh;
        }
    }
    char label[64];
    std::snprintf(label, sizeof(label), "%g ms", scale);
    ov.line({x, y}, {x + w, y}, 1.0f, glm::vec4(1.0f, 1.0f, 1.0f, 0.5f));
    ov.text(x + 4.0f, y + 3.0f, label, glm::vec4(1.0f), 2.0f);
    // Legend to the right of the graph, one coloured square per pass, in columns of four.
    const float rowH = 16.0f;
    float lx = x + w + 8.0f, ly = y, columnW = 0.0f;
    for (size_t s = 0; s < names_.size(); ++s) {
        if (s > 0 && s % 4 == 0) {
            lx += columnW + 12.0f;
            ly = y;
            columnW = 0.0f;
        }
        const float textW = OverlayBuilder::textSize(names_[s], 1.0f).x;
        ov.rect(lx, ly, textW + 16.0f, rowH, glm::vec4(0.0f, 0.0f, 0.0f, 0.6f));
        ov.rect(lx + 2.0f, ly + 3.0f, 10.0f, 10.0f, seriesColor(s));
        ov.text(lx + 14.0f, ly + 4.0f, names_[s], glm::vec4(1.0f), 1.0f);
        columnW = std::max(columnW, textW + 16.0f);
        ly += rowH;
    }
}

} // namespace fl::overlay
