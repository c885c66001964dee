#pragma once
// The live status line of a long command (search, sweep, compare) on stderr. On a terminal it
// is redrawn in place with a carriage return; anywhere else (a log file, a pipe) a redrawn
// line would pile up as one ever-growing line, so it is written as whole lines instead: the
// first status, then one every `interval` seconds, and the last one.
#include <cstdio>
#include <string>

namespace droptort {

class ProgressLine {
  public:
    // Not thread-safe: one caller at a time (or under the caller's lock).
    ProgressLine(std::FILE* out, bool terminal, double interval_seconds = 10.0);
    // For stderr, in the mode isatty() says.
    static ProgressLine for_stderr();

    // The current status at time t (seconds from any fixed origin, increasing).
    void update(const std::string& text, double t);
    // Ends the display: the last status is on screen (or in the file) as a whole line.
    void finish();

  private:
    std::FILE* out_;
    bool terminal_;
    double interval_;
    double last_print_ = 0.0;
    bool printed_any_ = false;
    bool last_printed_ = true;  // the latest update's text has been written
    std::size_t shown_length_ = 0;
    std::string last_;
};

}  // namespace droptort
