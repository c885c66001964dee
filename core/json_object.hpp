#pragma once
// Strict reading of a JSON object: typed fields, the field's path in every error, and a
// final check that rejects keys nobody asked for (a typo must not be silently ignored).
#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace droptort {

class JsonObject {
public:
    // Throws InputError if j is not an object.
    JsonObject(const nlohmann::json& j, std::string path);

    // Optional fields: leave 'out' untouched and return false when absent.
    bool get(const char* key, double& out);
    bool get(const char* key, int& out);
    bool get(const char* key, long& out);
    bool get(const char* key, std::uint64_t& out);
    bool get(const char* key, bool& out);
    bool get(const char* key, std::string& out);
    // A non-empty array of numbers.
    bool get(const char* key, std::vector<double>& out);
    // The raw value of an optional field (nullptr when absent); the caller checks its type.
    const nlohmann::json* raw(const char* key);
    // A required field: throws InputError naming it when absent.
    const nlohmann::json& need(const char* key);

    std::string path_of(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
    // Throws InputError naming the first key that was never read.
    void finish() const;

private:
    const nlohmann::json& j_;
    std::string path_;
    std::set<std::string> seen_;
};

// Type-checked conversions of a value at a path (used for array elements too).
double json_double(const nlohmann::json& v, const std::string& path);
long json_integer(const nlohmann::json& v, const std::string& path, long lo, long hi);

// The document's "schema" if it is an object with a string "schema", else "" (never throws).
std::string schema_of(const nlohmann::json& j);

// A number as error messages show it: the shortest text that reads back exactly.
std::string number_text(double v);

// A double as written files hold it: a finite one as a number, NaN and infinities as null
// (JSON has neither); number_or_nan reads such a value back, null as NaN.
nlohmann::json finite_or_null(double v);
double number_or_nan(const nlohmann::json& j);

}  // namespace droptort
