#include "capture/background_writer.h"

#include <utility>

namespace fl {

BackgroundWriter::~BackgroundWriter() {
    if (thread_.joinable()) thread_.join();
}

void BackgroundWriter::submit(std::function<void()> write) {
    finish();
    thread_ = std::thread([this, write = std::move(write)] {
        try {
            write();
        } catch (...) {
            error_ = std::current_exception();
        }
    });
}

void BackgroundWriter::finish() {
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

} // namespace fl
