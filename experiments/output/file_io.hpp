#pragma once
// Files as the CLI sees them: reading with one-line errors, atomic writes (temp + rename),
// so an interrupted or failed command never leaves a half-written result behind.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace droptort {

// Throws InputError("<what>", "cannot read '<path>': <reason>").
std::string read_text_file(const std::string& path, const std::string& what);
// Parses a JSON file; malformed JSON is an InputError naming the file and position.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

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

// The whole lines of a JSON Lines file that an append-and-flush writer may have been killed
// in: reading stops at the first torn or malformed line and the file is cut back to the
// lines before it. A missing file gives no lines.
std::vector<nlohmann::json> read_json_lines_truncating(const std::filesystem::path& file);

// Output destination check before any work: the name must not be a directory and its folder
// must be creatable (it is created when the file is written). Throws InputError naming the flag.
void prepare_output(const std::string& path, const std::string& flag);

}  // namespace droptort
