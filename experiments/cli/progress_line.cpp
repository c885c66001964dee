#include "experiments/cli/progress_line.hpp"

#include <unistd.h>

namespace droptort {

ProgressLine::ProgressLine(std::FILE* out, bool terminal, double interval_seconds)
    : out_(out), terminal_(terminal), interval_(interval_seconds) {}

ProgressLine ProgressLine::for_stderr() {
    return ProgressLine(stderr, ::isatty(STDERR_FILENO) == 1);
}

void ProgressLine::update(const std::string& text, double t) {
    last_ = text;
    if (terminal_) {
        // Spaces over what is left of a longer previous status.
        const std::size_t pad = shown_length_ > text.size() ? shown_length_ - text.size() : 0;
        std::fprintf(out_, "\r%s%s", text.c_str(), std::string(pad, ' ').c_str());
        std::fflush(out_);
        shown_length_ = text.size();
        printed_any_ = true;
        return;
    }
    if (printed_any_ && t - last_print_ < interval_) {
        last_printed_ = false;
        return;
    }
    std::fprintf(out_, "%s\n", text.c_str());
    std::fflush(out_);
    printed_any_ = last_printed_ = true;
    last_print_ = t;
}

void ProgressLine::finish() {
    if (terminal_) {
        if (printed_any_) std::fprintf(out_, "\n");
    } else if (!last_printed_) {
        std::fprintf(out_, "%s\n", last_.c_str());
    }
    std::fflush(out_);
    last_printed_ = true;
    shown_length_ = 0;
    printed_any_ = false;
}

}  // namespace droptort
