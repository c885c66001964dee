#pragma once
// Files as the CLI writes them: atomic writes (temp + rename), so an interrupted or failed
// command never leaves a half-written result behind. (Reading: core/json_file.hpp.)
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "core/json_file.hpp"

namespace droptort {

// A file written next to its destination and renamed into place by commit(). Destroying an
// uncommitted one removes the temporary, so nothing half-written survives an error.
class PendingFile {
public:
    explicit PendingFile(std::filesystem::path dest);
    ~PendingFile();
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    const std::filesystem::path& temp_path() const { return temp_; }
    void write(const std::string& content);  // writes the whole temporary file
    void commit();                           // rename onto the destination

private:
    std::filesystem::path dest_, temp_;
    bool committed_ = false;
};

// Writes 'text' to 'path' atomically (a PendingFile written and committed at once).
void write_file(const std::filesystem::path& path, const std::string& text);

// Output destination check before any work: the name must not be a directory and its folder
// must be creatable (it is created when the file is written). Throws InputError naming the flag.
void prepare_output(const std::string& path, const std::string& flag);

}  // namespace droptort
