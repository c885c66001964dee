#pragma once
// The one exception type for bad user input (files, flags, parameters).
// The CLI maps it to exit code 2 with its one-line message; everything else is a runtime failure.
#include <stdexcept>
#include <string>

namespace droptort {

class InputError : public std::runtime_error {
public:
    InputError(std::string field, std::string problem)
        : std::runtime_error(field.empty() ? problem : field + ": " + problem),
          field_(std::move(field)),
          problem_(std::move(problem)) {}
    const std::string& field() const { return field_; }
    const std::string& problem() const { return problem_; }
    // The same problem reported under another name (a JSON path, a command-line flag).
    InputError renamed(std::string field) const { return InputError(std::move(field), problem_); }

private:
    std::string field_;
    std::string problem_;
};

// Throws InputError(field, "must be " + range) unless ok: a config's range check in one line.
inline void require(bool ok, const std::string& field, const std::string& range) {
    if (!ok) throw InputError(field, "must be " + range);
}

}  // namespace droptort
