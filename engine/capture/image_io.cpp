#include "capture/image_io.h"

#include "capture/atomic_file.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "core/text_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <Imath/half.h>

#include <stb_image.h>
#include <stb_image_write.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

namespace fl {
namespace {

const char* kChannels[4] = {"R", "G", "B", "A"};

std::string channelName(const std::string& layer, int c) {
    return layer.empty() ? kChannels[c] : layer + "." + kChannels[c];
}

// An encoded file written with every call checked, the error named (errno): a full disk or a file-size limit
// is a UserError and the temporary file is removed (writeAtomically); the encoders' own file writers ignore
// some errors (stbi_write_png: fwrite and fclose; OpenEXR: the line offsets written by ~OutputFile).
void writeBytes(const std::string& path, const std::string& temp, const std::vector<char>& bytes) {
    FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file) throwUserError(path, 0, std::string("cannot write (") + std::strerror(errno) + ")");
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    const int writeErrno = errno;
    if (std::fclose(file) != 0 || !written)
        throwUserError(path, 0, std::string("cannot write (") + std::strerror(written ? errno : writeErrno) + ")");
}

// OpenEXR's output into memory (then writeBytes).
class MemoryStream : public Imf::OStream {
public:
    MemoryStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        if (pos_ + size_t(n) > bytes.size()) bytes.resize(pos_ + size_t(n));
        std::memcpy(bytes.data() + pos_, c, size_t(n));
        pos_ += size_t(n);
    }
    uint64_t tellp() override { return pos_; }
    void seekp(uint64_t pos) override { pos_ = size_t(pos); }
    std::vector<char> bytes;

private:
    size_t pos_ = 0;
};

} // namespace

void writeExr(const std::string& path, int width, int height, const std::vector<ExrLayer>& layers,
              const std::map<std::string, std::string>& attributes, ExrPixelType type) {
    const size_t count = size_t(width) * size_t(height);
    writeAtomically(path, [&](const std::string& temp) {
        Imf::Header header(width, height);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const auto& [key, value] : attributes)
            header.insert(key, Imf::StringAttribute(value));
        Imf::PixelType pixelType = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
        // Planar copies per channel: OpenEXR reads strided memory, but half needs its own storage anyway.
        std::vector<std::vector<Imath::half>> halves;
        std::vector<std::vector<float>> floats;
        Imf::FrameBuffer frame;
        for (const ExrLayer& layer : layers) {
            for (int c = 0; c < 4; ++c) {
                std::string name = channelName(layer.name, c);
                header.channels().insert(name, Imf::Channel(pixelType));
                if (pixelType == Imf::HALF) {
                    halves.emplace_back(count);
                    for (size_t i = 0; i < count; ++i)
                        halves.back()[i] = Imath::half(layer.rgba[i * 4 + c]);
                    frame.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.back().data()),
                                                  sizeof(Imath::half), sizeof(Imath::half) * width));
                } else {
                    floats.emplace_back(count);
                    for (size_t i = 0; i < count; ++i)
                        floats.back()[i] = layer.rgba[i * 4 + c];
                    frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(floats.back().data()),
                                                  sizeof(float), sizeof(float) * width));
                }
            }
        }
        MemoryStream stream;
        try {
            Imf::OutputFile file(stream, header);
            file.setFrameBuffer(frame);
            file.writePixels(height);
        } catch (const std::exception& e) {
            throwUserError(path, 0, std::string("cannot write EXR: ") + e.what());
        }
        writeBytes(path, temp, stream.bytes);
    });
}

namespace {

constexpr size_t kRunsPast = ~size_t(0);

uint32_t readU32(const std::vector<unsigned char>& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

// The bytes OpenEXR 3.1 reads for an attribute value of `type` at `at` (ImfStandardAttributes, "The OpenEXR
// File Layout"), or kRunsPast when that reading would leave the `size` bytes the header states; `size` itself
// for types read by their size (string, floatvector, opaque types it does not know).
size_t exrContentSize(const std::vector<unsigned char>& b, size_t at, size_t size, const std::string& type) {
    static const std::map<std::string, size_t> fixed = {
        {"box2i", 16}, {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
        {"double", 8}, {"envmap", 1}, {"float", 4}, {"int", 4}, {"keycode", 28}, {"lineOrder", 1},
        {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128}, {"rational", 8}, {"tiledesc", 9},
        {"timecode", 8}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24}};
    if (auto it = fixed.find(type); it != fixed.end()) return it->second;
    const size_t end = at + size;
    if (type == "chlist") { // per channel: name NUL (at most 255 characters), 16 bytes; an empty name ends it
        size_t p = at;
        for (;;) {
            const size_t start = p;
            while (p < end && b[p] != 0) ++p;
            if (p >= end || p - start > 255) return kRunsPast;
            if (p++ == start) return p - at;
            if (end - p < 16) return kRunsPast;
            p += 16;
        }
    }
    if (type == "stringvector") { // int32 length, that many bytes, until the stated size is read
        size_t p = at;
        while (p < end) {
            if (end - p < 4) return kRunsPast;
            const uint32_t length = readU32(b, p);
            p += 4;
            if (length > end - p) return kRunsPast;
            p += length;
        }
        return p - at;
    }
    if (type == "preview") { // width, height, then 4 bytes per pixel
        if (size < 8) return kRunsPast;
        const uint64_t pixels = uint64_t(readU32(b, at)) * readU32(b, at + 4);
        return pixels > (size - 8) / 4 ? kRunsPast : size_t(8 + 4 * pixels);
    }
    return size;
}

// Walks the EXR header(s) before OpenEXR reads them: every attribute's stated size must fit in the file.
// OpenEXR 3.1 allocates a string attribute of the stated size before reading it, so a 2 KB file asked for
// gigabytes and took seconds (a fuzzing finding). Layout (OpenEXR, "The OpenEXR File Layout"): magic
// 76 2f 31 01, a version word whose bit 12 marks multi-part files, then per part attributes
// (name NUL, type NUL, int32 size, value) ended by an empty name; multi-part files end with an empty header.
// OpenEXR 3.1 reads the values of the types it knows by their content, not by the stated size (a channel
// list up to its empty name, a string vector by its own lengths, a box2i as 16 bytes, a preview by its
// width and height): where content and size disagree its parse leaves this walk's, and a 2 KB file again
// asked for gigabytes (a fuzzing finding). So those contents are walked too and must end where the size says.
void checkExrHeaderSizes(const std::string& path) {
    const std::vector<unsigned char> bytes = readBinaryFile(path);
    auto fail = [&](const std::string& what) { throwUserError(path, 0, "not a readable EXR file: " + what); };
    if (bytes.size() < 8 || bytes[0] != 0x76 || bytes[1] != 0x2f || bytes[2] != 0x31 || bytes[3] != 0x01)
        fail("no OpenEXR magic number");
    const bool multiPart = bytes[5] & 0x10;
    // OpenEXR reads at most 31 characters of a name or type (255 with the long-names flag, bit 10) and
    // parses on from there: a longer one would make its reading differ from this walk (a fuzzing finding).
    const size_t maxName = (bytes[5] & 0x04) ? 255 : 31;
    size_t pos = 8;
    auto cString = [&]() {
        const size_t start = pos;
        while (pos < bytes.size() && bytes[pos] != 0) ++pos;
        if (pos >= bytes.size()) fail("the header ends inside a name");
        if (pos - start > maxName)
            fail("an attribute name or type of " + std::to_string(pos - start) + " characters (at most " +
                 std::to_string(maxName) + ")");
        return std::string(bytes.begin() + long(start), bytes.begin() + long(pos++));
    };
    for (int part = 0;; ++part) {
        size_t attributes = 0;
        for (std::string name = cString(); !name.empty(); name = cString(), ++attributes) {
            const std::string type = cString();
            if (pos + 4 > bytes.size()) fail("the header ends inside attribute " + name);
            const uint32_t size = uint32_t(bytes[pos]) | uint32_t(bytes[pos + 1]) << 8 | uint32_t(bytes[pos + 2]) << 16 |
                                  uint32_t(bytes[pos + 3]) << 24;
            pos += 4;
            if (size > bytes.size() - pos)
                fail("attribute " + name + " states " + std::to_string(int32_t(size)) + " bytes, the file holds " +
                     std::to_string(bytes.size() - pos) + " more");
            // The data window before OpenEXR sizes its line buffers from it (a 640-byte file with a window
            // 2.5 million pixels wide made it allocate 650 MB: an env_exr fuzzing finding).
            if (name == "dataWindow" && type == "box2i" && size == 16) {
                auto at = [&](size_t i) { return int64_t(int32_t(readU32(bytes, pos + 4 * i))); };
                limits::checkImageSize(path, at(2) - at(0) + 1, at(3) - at(1) + 1);
            }
            const size_t content = exrContentSize(bytes, pos, size, type);
            if (content != size)
                fail("attribute " + name + " (" + type + ") states " + std::to_string(size) + " bytes, its content " +
                     (content == kRunsPast ? std::string("runs past them")
                                           : "ends after " + std::to_string(content)));
            pos += size;
        }
        if (!multiPart || attributes == 0) return;
    }
}

} // namespace

ExrImage readExr(const std::string& path) {
    ExrImage image;
    checkExrHeaderSizes(path);
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        Imath::Box2i dw = header.dataWindow();
        // In 64 bits: a data window of +-2^31 would overflow int.
        limits::checkImageSize(path, int64_t(dw.max.x) - dw.min.x + 1, int64_t(dw.max.y) - dw.min.y + 1);
        image.width = dw.max.x - dw.min.x + 1;
        image.height = dw.max.y - dw.min.y + 1;
        for (auto it = header.begin(); it != header.end(); ++it)
            if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
                image.attributes[it.name()] = s->value();
        std::set<std::string> layerNames;
        header.channels().layers(layerNames);
        bool hasDefault = false;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
            if (std::string(it.name()).find('.') == std::string::npos)
                hasDefault = true;
        if (hasDefault)
            image.layers.push_back("");
        image.layers.insert(image.layers.end(), layerNames.begin(), layerNames.end());
        limits::checkAtMost(path, 0, "the number of EXR layers", image.layers.size(), limits::kMaxExrLayers);
        // Every layer is read as float RGBA: bound the pixels of all layers together.
        limits::checkAtMost(path, 0, "the pixels of all EXR layers (width x height x layers)",
                            uint64_t(image.width) * uint64_t(image.height) * image.layers.size(),
                            limits::kMaxImagePixels);
        const size_t count = size_t(image.width) * image.height;
        Imf::FrameBuffer frame;
        for (const std::string& layer : image.layers) {
            std::vector<float>& rgba = image.rgba[layer];
            rgba.assign(count * 4, 0.0f);
            for (int c = 0; c < 4; ++c) {
                // Slice::Make places the data window's origin at the first pixel in integer arithmetic: the
                // pointer arithmetic written out here overflowed for a window far from (0, 0) (undefined
                // behaviour, an env_exr fuzzing finding).
                frame.insert(channelName(layer, c),
                             Imf::Slice::Make(Imf::FLOAT, rgba.data() + c, dw, 4 * sizeof(float),
                                              4 * sizeof(float) * image.width, 1, 1, c == 3 ? 1.0 : 0.0));
            }
        }
        file.setFrameBuffer(frame);
        file.readPixels(dw.min.y, dw.max.y);
    } catch (const UserError&) {
        throw;
    } catch (const std::exception& e) {
        throwUserError(path, 0, std::string("cannot read EXR: ") + e.what());
    }
    return image;
}

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba8) {
    if (rgba8.size() != size_t(width) * height * 4)
        throwUserError(path, 0, "PNG data size does not match its dimensions");
    // Encoded in memory, then written by writeBytes: stbi_write_png ignores fwrite's and fclose's errors, so a
    // full disk left a truncated PNG that the rename then put under the final name.
    std::vector<char> png;
    auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<char>*>(context);
        out->insert(out->end(), static_cast<char*>(data), static_cast<char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, width, height, 4, rgba8.data(), width * 4))
        throwUserError(path, 0, "cannot encode PNG");
    writeAtomically(path, [&](const std::string& temp) { writeBytes(path, temp, png); });
}

PngImage readPng(const std::string& path) {
    PngImage image;
    int channels = 0;
    if (!stbi_info(path.c_str(), &image.width, &image.height, &channels))
        throwUserError(path, 0, std::string("cannot read image: ") + stbi_failure_reason());
    limits::checkImageSize(path, image.width, image.height);
    unsigned char* data = stbi_load(path.c_str(), &image.width, &image.height, &channels, 4);
    if (!data)
        throwUserError(path, 0, std::string("cannot read image: ") + stbi_failure_reason());
    image.rgba8.assign(data, data + size_t(image.width) * image.height * 4);
    stbi_image_free(data);
    return image;
}

} // namespace fl
