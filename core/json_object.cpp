#include "core/json_object.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "core/input_error.hpp"
#include "core/nearest_name.hpp"

namespace droptort {

JsonObject::JsonObject(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object())
        throw InputError(path_.empty() ? "(document)" : path_,
                         std::string("must be a JSON object (got ") + j_.type_name() + ")");
}

const nlohmann::json* JsonObject::raw(const char* key) {
    seen_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
}

const nlohmann::json& JsonObject::need(const char* key) {
    const nlohmann::json* v = raw(key);
    if (!v) throw InputError(path_of(key), "is required but missing");
    return *v;
}

nlohmann::json finite_or_null(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double number_or_nan(const nlohmann::json& j) {
    return j.is_null() ? NAN : j.get<double>();
}

double json_double(const nlohmann::json& v, const std::string& path) {
    if (!v.is_number())
        throw InputError(path, std::string("must be a number (got ") + v.type_name() + ")");
    return v.get<double>();
}

long json_integer(const nlohmann::json& v, const std::string& path, long lo, long hi) {
    const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (v.is_number_unsigned()) {
        const auto u = v.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(hi) || (lo > 0 && u < static_cast<std::uint64_t>(lo)))
            throw InputError(path, "must be " + range + " (got " + std::to_string(u) + ")");
        return static_cast<long>(u);
    }
    if (!v.is_number_integer())
        throw InputError(path, "must be " + range + " (got " + v.type_name() + ")");
    const long x = v.get<long>();
    if (x < lo || x > hi) throw InputError(path, "must be " + range + " (got " + std::to_string(x) + ")");
    return x;
}

bool JsonObject::get(const char* key, double& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    out = json_double(*v, path_of(key));
    return true;
}

bool JsonObject::get(const char* key, long& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    out = json_integer(*v, path_of(key), std::numeric_limits<long>::min(), std::numeric_limits<long>::max());
    return true;
}

bool JsonObject::get(const char* key, int& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    out = static_cast<int>(json_integer(*v, path_of(key), std::numeric_limits<int>::min(),
                                        std::numeric_limits<int>::max()));
    return true;
}

bool JsonObject::get(const char* key, std::uint64_t& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<long>() >= 0))
        throw InputError(path_of(key), std::string("must be a non-negative integer (got ") + v->type_name() + ")");
    out = v->get<std::uint64_t>();
    return true;
}

bool JsonObject::get(const char* key, bool& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    if (!v->is_boolean())
        throw InputError(path_of(key), std::string("must be true or false (got ") + v->type_name() + ")");
    out = v->get<bool>();
    return true;
}

bool JsonObject::get(const char* key, std::string& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    if (!v->is_string())
        throw InputError(path_of(key), std::string("must be a string (got ") + v->type_name() + ")");
    out = v->get<std::string>();
    return true;
}

bool JsonObject::get(const char* key, std::vector<double>& out) {
    const nlohmann::json* v = raw(key);
    if (!v) return false;
    if (!v->is_array() || v->empty()) throw InputError(path_of(key), "must be a non-empty array of numbers");
    out.clear();
    for (std::size_t i = 0; i < v->size(); ++i) out.push_back(json_double((*v)[i], path_of(key) + "[" + std::to_string(i) + "]"));
    return true;
}

std::string schema_of(const nlohmann::json& j) {
    if (!j.is_object()) return "";
    const auto it = j.find("schema");
    return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

std::string number_text(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
    return std::string(buf, r.ptr);
}

void JsonObject::finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
        if (seen_.count(it.key())) continue;
        // Every key asked for is a valid one (asked for whether present or not).
        const std::vector<std::string> valid(seen_.begin(), seen_.end());
        throw InputError(path_of(it.key().c_str()), "unknown key" + did_you_mean(it.key(), valid) +
                                                        (valid.empty() ? "" : "; valid keys: " + name_list(valid)));
    }
}

}  // namespace droptort
