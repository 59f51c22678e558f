// The project's JSON reader (capture scripts and other settings files).
#include "fuzz_input.h"

#include "core/error.h"
#include "core/json_doc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fl::fuzz::inputFile(data, size, "input.json");
    try {
        fl::readJsonFile(path);
    } catch (const fl::UserError&) {
    }
    return 0;
}
