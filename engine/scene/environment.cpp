#include "scene/environment.h"

#include "core/error.h"
#include "core/input_limits.h"
#include "core/text_file.h"

#include <cstdlib>
#include <cstring>

#include <stb_image.h>

namespace fl::scene {
namespace {

// Reads the Radiance header as stb_image's HDR reader does (one token a line, at most 1023 characters,
// the rest of a longer line skipped) and checks the run-length encoded scanlines that follow before
// stb_image decodes them. Debian's stb_image (2022-09) loops forever on a run of length 0 or on data
// that ends inside an encoded scanline (both read as count 0 and make no progress): a 152-byte file hung
// `flarelab render --environment` (a fuzzing finding). Radiance's format: Greg Ward, "Real Pixels",
// Graphics Gems II, 1991, and the RGBE new-style run-length encoding of the Radiance sources.
class HdrScan {
public:
    HdrScan(const std::vector<unsigned char>& bytes, std::string name) : b_(bytes), name_(std::move(name)) {}

    // Width and height from the header; throws UserError for a header stb_image would refuse or a data
    // block it would loop on.
    void check(int& width, int& height) {
        const std::string id = token();
        if (id != "#?RADIANCE" && id != "#?RGBE") fail("not a Radiance HDR file (no #?RADIANCE line)");
        bool rgbe = false;
        for (std::string t = token(); !t.empty(); t = token()) rgbe = rgbe || t == "FORMAT=32-bit_rle_rgbe";
        if (!rgbe) fail("unsupported HDR format (FORMAT=32-bit_rle_rgbe expected)");
        const std::string size = token();
        if (size.compare(0, 3, "-Y ") != 0) fail("unsupported HDR data layout (-Y H +X W expected)");
        char* end = nullptr;
        const long h = std::strtol(size.c_str() + 3, &end, 10);
        while (*end == ' ') ++end;
        if (std::strncmp(end, "+X ", 3) != 0) fail("unsupported HDR data layout (-Y H +X W expected)");
        const long w = std::strtol(end + 3, nullptr, 10);
        limits::checkImageSize(name_, w, h);
        width = int(w), height = int(h);
        if (width < 8 || width >= 32768) return; // flat RGBE: read pixel by pixel, always ends
        for (int j = 0; j < height; ++j) {
            if (pos_ + 4 > b_.size()) fail("the pixel data ends at scanline " + std::to_string(j + 1));
            if (b_[pos_] != 2 || b_[pos_ + 1] != 2 || (b_[pos_ + 2] & 0x80)) return; // flat from here on
            const int length = (b_[pos_ + 2] << 8) | b_[pos_ + 3];
            pos_ += 4;
            if (length != width) return; // stb_image refuses it itself
            for (int channel = 0; channel < 4; ++channel)
                for (int i = 0; i < width;) {
                    if (pos_ >= b_.size()) fail("the pixel data ends inside scanline " + std::to_string(j + 1));
                    int count = b_[pos_++];
                    const bool run = count > 128;
                    if (run) count -= 128;
                    if (count == 0)
                        fail("a run of length 0 in scanline " + std::to_string(j + 1) + " (corrupt RLE data)");
                    if (count > width - i) return; // stb_image refuses it itself
                    pos_ += run ? 1 : size_t(count);
                    i += count;
                }
        }
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throwUserError(name_ + ": " + what); }
    std::string token() {
        std::string t;
        while (pos_ < b_.size() && b_[pos_] != '\n') {
            if (t.size() < 1023) t += char(b_[pos_]);
            ++pos_;
        }
        if (pos_ < b_.size()) ++pos_;
        return t;
    }
    const std::vector<unsigned char>& b_;
    std::string name_;
    size_t pos_ = 0;
};

} // namespace

EnvironmentMap loadEnvironmentHdr(const std::filesystem::path& path) {
    const std::string name = path.string();
    const std::vector<unsigned char> bytes = readBinaryFile(path);
    int w = 0, h = 0, channels = 0;
    HdrScan(bytes, name).check(w, h);
    float* data = stbi_loadf_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, 3);
    if (!data) throwUserError(name + ": cannot read as an HDR image (" + stbi_failure_reason() + ")");
    EnvironmentMap env;
    env.width = uint32_t(w);
    env.height = uint32_t(h);
    env.rgb.assign(data, data + size_t(w) * h * 3);
    stbi_image_free(data);
    return env;
}

} // namespace fl::scene
