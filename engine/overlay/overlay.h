#pragma once
// The overlay: text, lines and filled rectangles in pixel coordinates, built on the CPU each frame and drawn
// by our own pipeline over the tone-mapped frame (no ImGui). Text comes from stb_easy_font, whose glyphs are
// made of axis-aligned quads: scaled by an integer they stay crisp at any window size.

#include "shared.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <string>
#include <vector>

namespace fl::overlay {

using Vertex = gpu::OverlayVertex; // shaders/shared.h

class OverlayBuilder {
public:
    void clear() { vertices_.clear(); }
    // Text with its top-left corner at (x, y); `scale` multiplies stb_easy_font's 1-pixel segments.
    void text(float x, float y, const std::string& text, glm::vec4 color, float scale = 2.0f);
    void rect(float x, float y, float w, float h, glm::vec4 color);
    void line(glm::vec2 a, glm::vec2 b, float widthPx, glm::vec4 color);
    // Width and height of `text` in pixels at `scale`.
    static glm::vec2 textSize(const std::string& text, float scale = 2.0f);
    const std::vector<Vertex>& vertices() const { return vertices_; } // triangle list
    bool empty() const { return vertices_.empty(); }

    // The axis-aligned quads (x0, y0, x1, y1) that text() emits: for tests that check exact pixels.
    static std::vector<glm::vec4> textQuads(float x, float y, const std::string& text, float scale = 2.0f);

private:
    std::vector<Vertex> vertices_;
};

} // namespace fl::overlay
