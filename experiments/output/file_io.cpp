#include "experiments/output/file_io.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/input_error.hpp"

namespace droptort {

namespace fs = std::filesystem;

PendingFile::PendingFile(fs::path dest) : dest_(std::move(dest)) {
    temp_ = dest_;
    temp_ += ".tmp." + std::to_string(::getpid());
}

PendingFile::~PendingFile() {
    if (!committed_) {
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void PendingFile::write(const std::string& content) {
    if (dest_.has_parent_path()) fs::create_directories(dest_.parent_path());
    std::ofstream out(temp_, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + temp_.string() + "': " + std::strerror(errno));
}

void PendingFile::commit() {
    std::error_code ec;
    fs::rename(temp_, dest_, ec);
    if (ec) throw std::runtime_error("cannot move result into '" + dest_.string() + "': " + ec.message());
    committed_ = true;
}

void write_file(const fs::path& path, const std::string& text) {
    PendingFile f(path);
    f.write(text);
    f.commit();
}

void prepare_output(const std::string& path, const std::string& flag) {
    if (path.empty()) throw InputError(flag, "needs a file name");
    const fs::path p(path);
    std::error_code ec;
    if (fs::is_directory(p, ec)) throw InputError(flag, "'" + path + "' is a directory, expected a file name");
    // The folder is created only when the file is written (PendingFile::write): a command that
    // fails later leaves nothing behind. Here it must be creatable: its nearest existing
    // ancestor must be a folder.
    for (fs::path a = p.parent_path(); !a.empty(); a = a.parent_path()) {
        if (!fs::exists(a, ec)) {
            if (a == a.parent_path()) break;
            continue;
        }
        if (!fs::is_directory(a, ec))
            throw InputError(flag, "cannot create folder '" + p.parent_path().string() + "': '" + a.string() +
                                       "' is not a folder");
        break;
    }
}

}  // namespace droptort
