#include "search/eval_record.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/json_object.hpp"

namespace droptort {

std::uint64_t hash_candidate(std::span<const double> x) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the doubles' bytes
    for (double v : x) {
        unsigned char b[sizeof(double)];
        std::memcpy(b, &v, sizeof b);
        for (unsigned char c : b) {
            h ^= c;
            h *= 1099511628211ull;
        }
    }
    return h;
}

bool same_candidate(std::span<const double> a, std::span<const double> b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

namespace {

// JSON of one field's value, and its strict reading.
nlohmann::json to_json_value(double v) {
    return finite_or_null(v);
}
template <class T>
nlohmann::json to_json_value(const T& v) {
    return nlohmann::json(v);
}

void read_value(JsonObject& o, const char* key, double& out) {
    const nlohmann::json& v = o.need(key);
    out = v.is_null() ? NAN : json_double(v, o.path_of(key));
}
void read_value(JsonObject& o, const char* key, std::vector<int>& out) {
    const nlohmann::json& v = o.need(key);
    if (!v.is_array()) throw InputError(o.path_of(key), "must be an array of grain indices");
    out.clear();
    for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(static_cast<int>(json_integer(v[i], o.path_of(key) + "[" + std::to_string(i) + "]", 0,
                                                    std::numeric_limits<int>::max())));
}
template <class T>
void read_value(JsonObject& o, const char* key, T& out) {
    if (!o.get(key, out)) throw InputError(o.path_of(key), "is required but missing");
}

// The spill's raw bytes of one field (a string and a list: their length first).
template <class T>
void put(std::FILE* f, const T& v) {
    if (std::fwrite(&v, sizeof v, 1, f) != 1) throw std::runtime_error("cannot write a multi-start run's trace");
}
void put(std::FILE* f, const std::string& v) {
    put(f, static_cast<std::uint32_t>(v.size()));
    if (!v.empty() && std::fwrite(v.data(), 1, v.size(), f) != v.size())
        throw std::runtime_error("cannot write a multi-start run's trace");
}
void put(std::FILE* f, const std::vector<int>& v) {
    put(f, static_cast<std::uint32_t>(v.size()));
    if (!v.empty() && std::fwrite(v.data(), sizeof(int), v.size(), f) != v.size())
        throw std::runtime_error("cannot write a multi-start run's trace");
}
template <class T>
void get(std::FILE* f, T& v) {
    if (std::fread(&v, sizeof v, 1, f) != 1) throw std::runtime_error("cannot read a multi-start run's trace back");
}
void get(std::FILE* f, std::string& v) {
    std::uint32_t n = 0;
    get(f, n);
    v.resize(n);
    if (n && std::fread(v.data(), 1, n, f) != n) throw std::runtime_error("cannot read a multi-start run's trace back");
}
void get(std::FILE* f, std::vector<int>& v) {
    std::uint32_t n = 0;
    get(f, n);
    v.resize(n);
    if (n && std::fread(v.data(), sizeof(int), n, f) != n)
        throw std::runtime_error("cannot read a multi-start run's trace back");
}

// trace.csv cells.
enum CsvFormat { csv_none, csv_int, csv_g17, csv_fixed3, csv_g6, csv_bool, csv_text };
void cell(std::string& s, CsvFormat fmt, double v) {
    char b[40];
    std::snprintf(b, sizeof b, fmt == csv_fixed3 ? "%.3f" : fmt == csv_g6 ? "%.6g" : "%.17g", v);
    s += b;
}
void cell(std::string& s, CsvFormat, long v) { s += std::to_string(v); }
void cell(std::string& s, CsvFormat, int v) { s += std::to_string(v); }
void cell(std::string& s, CsvFormat, bool v) { s += v ? "1" : "0"; }
void cell(std::string& s, CsvFormat, const std::string& v) { s += v; }
template <class T>
void cell(std::string&, CsvFormat, const T&) {}  // not a column

template <class T>
const char* type_name() {
    if constexpr (std::is_same_v<T, double>) return "number";
    else if constexpr (std::is_same_v<T, bool>) return "boolean";
    else if constexpr (std::is_same_v<T, std::string>) return "text";
    else if constexpr (std::is_same_v<T, std::vector<int>>) return "integer list";
    else return "integer";
}

}  // namespace

nlohmann::json record_to_json(const EvalRecord& r) {
    nlohmann::json j = nlohmann::json::object();
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) \
    if (*key) j[key] = to_json_value(r.member);
#include "search/eval_record_fields.inl"
    return j;
}

// Keys of fields added after checkpoints were first written: a line without one (an earlier
// version's) reads it as its default, so such a checkpoint still resumes.
namespace {
bool optional_key(const char* key) { return std::strcmp(key, "sc") == 0 || std::strcmp(key, "c") == 0; }
}  // namespace

EvalRecord record_from_json(const nlohmann::json& j, const std::string& where) {
    JsonObject o(j, where);
    EvalRecord r;
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) \
    if (*key && !(optional_key(key) && !j.contains(key))) read_value(o, key, r.member);
#include "search/eval_record_fields.inl"
    o.finish();
    return r;
}

void write_record(std::FILE* f, const EvalRecord& r) {
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) put(f, r.member);
#include "search/eval_record_fields.inl"
}

bool read_record(std::FILE* f, EvalRecord& r) {
    const int c = std::fgetc(f);
    if (c == EOF) return false;
    std::ungetc(c, f);
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) get(f, r.member);
#include "search/eval_record_fields.inl"
    return true;
}

std::string trace_csv_header() {
    std::string s;
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) \
    if (csv != csv_none) s += (s.empty() ? "" : ",") + std::string(#name);
#include "search/eval_record_fields.inl"
    return s + "\n";
}

std::string trace_csv_row(const EvalRecord& r) {
    std::string s;
    bool first = true;
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) \
    if (csv != csv_none) {                                      \
        if (!first) s += ",";                                   \
        first = false;                                          \
        cell(s, csv, r.member);                                 \
    }
#include "search/eval_record_fields.inl"
    return s + "\n";
}

const std::vector<RecordField>& record_fields() {
    static const std::vector<RecordField> v = {
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc) {#name, key, type_name<type>(), csv != csv_none, doc},
#include "search/eval_record_fields.inl"
    };
    return v;
}

nlohmann::json record_fields_to_json() {
    nlohmann::json a = nlohmann::json::array();
    for (const RecordField& f : record_fields())
        a.push_back({{"name", f.name}, {"json", f.key}, {"type", f.type}, {"csv", f.csv}, {"doc", f.doc}});
    return a;
}

}  // namespace droptort
