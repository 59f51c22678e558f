#include "overlay/overlay.h"

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>

namespace fl::overlay {

std::vector<glm::vec4> OverlayBuilder::textQuads(float x, float y, const std::string& text, float scale) {
    struct EasyVertex {
        float x, y, z;
        unsigned char c[4];
    };
    std::vector<glm::vec4> quads;
    // stb_easy_font uses about 270 bytes a character; print line by line into a buffer of that size.
    std::vector<EasyVertex> buffer(text.size() * 80 + 64);
    std::string copy = text;
    unsigned char white[4] = {255, 255, 255, 255};
    int count = stb_easy_font_print(0.0f, 0.0f, copy.data(), white, buffer.data(), int(buffer.size() * sizeof(EasyVertex)));
    for (int q = 0; q < count; ++q) {
        const EasyVertex* v = &buffer[size_t(q) * 4];
        float x0 = std::min({v[0].x, v[1].x, v[2].x, v[3].x}), x1 = std::max({v[0].x, v[1].x, v[2].x, v[3].x});
        float y0 = std::min({v[0].y, v[1].y, v[2].y, v[3].y}), yMax = std::max({v[0].y, v[1].y, v[2].y, v[3].y});
        quads.push_back({x + x0 * scale, y + y0 * scale, x + x1 * scale, y + yMax * scale});
    }
    return quads;
}

void OverlayBuilder::text(float x, float y, const std::string& text, glm::vec4 color, float scale) {
    for (const glm::vec4& q : textQuads(std::round(x), std::round(y), text, scale))
        rect(q.x, q.y, q.z - q.x, q.w - q.y, color);
}

glm::vec2 OverlayBuilder::textSize(const std::string& text, float scale) {
    std::string copy = text;
    return glm::vec2(float(stb_easy_font_width(copy.data())), float(stb_easy_font_height(copy.data()))) * scale;
}

void OverlayBuilder::rect(float x, float y, float w, float h, glm::vec4 color) {
    Vertex a{{x, y, 0, 0}, color}, b{{x + w, y, 0, 0}, color}, c{{x + w, y + h, 0, 0}, color},
        d{{x, y + h, 0, 0}, color};
    vertices_.insert(vertices_.end(), {a, b, c, a, c, d});
}

void OverlayBuilder::line(glm::vec2 a, glm::vec2 b, float widthPx, glm::vec4 color) {
    glm::vec2 d = b - a;
    float len = std::sqrt(d.x * d.x + d.y * d.y);
    if (len <= 0.0f)
        return;
    glm::vec2 n = glm::vec2(-d.y, d.x) / len * (0.5f * widthPx);
    auto at = [](glm::vec2 p) { return glm::vec4(p, 0.0f, 0.0f); };
    Vertex p0{at(a + n), color}, p1{at(b + n), color}, p2{at(b - n), color}, p3{at(a - n), color};
    vertices_.insert(vertices_.end(), {p0, p1, p2, p0, p2, p3});
}

} // namespace fl::overlay
