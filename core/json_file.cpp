#include "core/json_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/input_error.hpp"

namespace droptort {

namespace fs = std::filesystem;

std::string read_text_file(const std::string& path, const std::string& what) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw InputError(what, "cannot read '" + path + "': is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(what, "cannot read '" + path + "': " + std::strerror(errno));
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw InputError(what, "cannot read '" + path + "': read error");
    return s.str();
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
    const std::string text = read_text_file(path, what);
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // malformed, or a number out of range (1e999)
        std::string msg = e.what();
        if (auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
        throw InputError(what, "'" + path + "' is not valid JSON: " + msg);
    }
}

std::vector<nlohmann::json> read_json_lines_truncating(const fs::path& file) {
    std::vector<nlohmann::json> out;
    std::ifstream in(file, std::ios::binary);
    if (!in) return out;
    std::string line;
    std::uintmax_t good = 0, pos = 0;
    while (std::getline(in, line)) {
        if (in.eof()) break;  // no newline: the writer was killed inside this line
        pos += line.size() + 1;
        try {
            out.push_back(nlohmann::json::parse(line));
        } catch (const nlohmann::json::exception&) {  // malformed, or a number out of range (1e999)
            break;
        }
        good = pos;
    }
    in.close();
    if (good != fs::file_size(file)) fs::resize_file(file, good);
    return out;
}

}  // namespace droptort
