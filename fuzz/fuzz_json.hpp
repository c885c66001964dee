#pragma once
// The one libFuzzer harness of every droptort JSON loader (fuzz/fuzz_<loader>.cpp):
// the input bytes are parsed as JSON and handed to the loader. Expected outcomes are a
// parsed document, a JSON parse error (a number overflow such as 1e999 included), or droptort's InputError (bad input, one line naming
// the field). Anything else - another exception (std::terminate), a crash, a hang, a leak or
// an AddressSanitizer / UndefinedBehaviorSanitizer report - is a bug libFuzzer reports.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"

namespace droptort::fuzz {

// The loader gets the document.
template <class Load>
int load_json(const std::uint8_t* data, std::size_t size, Load load) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(data, data + size);
    } catch (const nlohmann::json::exception&) {  // parse_error, or out_of_range 406: 1e999
        return 0;
    }
    try {
        load(j);
    } catch (const InputError&) {
    }
    return 0;
}

// The loader gets a file holding the bytes (readers of JSON Lines files, which also cut a
// torn last line off the file).
template <class Load>
int load_file(const std::uint8_t* data, std::size_t size, Load load) {
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("droptort_fuzz_" + std::to_string(::getpid()) + ".jsonl");
    if (std::FILE* f = std::fopen(file.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    try {
        load(file);
    } catch (const InputError&) {
    }
    return 0;
}

}  // namespace droptort::fuzz

// A fuzz target in one line: DROPTORT_FUZZ_JSON(j, loader(j, "where");)
#define DROPTORT_FUZZ_JSON(j, ...)                                                               \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {          \
        return droptort::fuzz::load_json(data, size, [](const nlohmann::json& j) { __VA_ARGS__ }); \
    }
// The same for a loader of a file: DROPTORT_FUZZ_FILE(path, reader(path);)
#define DROPTORT_FUZZ_FILE(path, ...)                                                                    \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {                  \
        return droptort::fuzz::load_file(data, size, [](const std::filesystem::path& path) { __VA_ARGS__ }); \
    }
