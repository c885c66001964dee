#pragma once
// What both halves of droptort._droptort need at the boundary: JSON text in, numpy arrays out.
#include <pybind11/numpy.h>

#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"

namespace droptort {

// A JSON document from Python's text; a parse error is an InputError naming 'what'.
inline nlohmann::json parse_json(const std::string& text, const std::string& what) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(what, std::string("is not valid JSON: ") + e.what());
    }
}

// A copy of v as a new 1-d numpy array.
template <class T>
pybind11::array_t<T> to_array(const std::vector<T>& v) {
    pybind11::array_t<T> a(static_cast<pybind11::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

}  // namespace droptort
