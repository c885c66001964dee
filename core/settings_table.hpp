#pragma once
/// \file
/// One table per settings struct (pagmo's parameter tables; Box2D's one list, many uses): each
/// setting's name, type, range and one-line doc, with its default read off the struct's own
/// default value. The table alone drives parsing and validation (strict: an unknown key names
/// the valid ones and the nearest), the settings written back (best.json, config.json), the
/// listings (`droptort optimizers NAME`) and the generated reference pages, so no setting is
/// spelled in more than one place.
///
/// A setting may apply only in some configurations (the robust objective's starts, an NLopt
/// algorithm's subsidiary): given where it does not apply, it is an error naming it, never a
/// silent drop; it is not written back there either. Composite settings take a whole table
/// into theirs (include): the ramp search's polish is the path-guided table.
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/nearest_name.hpp"

namespace droptort {

/// The type of a setting, as listings name it (setting_type_name).
enum class SettingType { real, integer, boolean, choice, text, real_list };

/// A numeric range; open ends exclude the bound.
struct Range {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    bool lo_open = false, hi_open = false;
};
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
inline Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }
inline Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

/// What a listing or the reference shows of one setting.
struct SettingInfo {
    std::string name;
    SettingType type = SettingType::real;
    nlohmann::json default_value;
    std::string range;    ///< "in (0, 1]", "an integer in [1, 4096]", "one of reject, penalty"
    std::string doc;
    std::string applies;  ///< "" (always) or when it applies, e.g. "kind robust"
};

std::string setting_type_name(SettingType t);
nlohmann::json setting_info_to_json(const SettingInfo& s);
/// "in (0, 1]" (integer: "an integer in [1, 4096]").
std::string range_text(const Range& r, bool integer);
bool in_range(double v, const Range& r);

/// The settings table of the settings struct S: parsing, validation, writing back, listing.
template <class S>
class SettingsTable {
public:
    using Path = std::function<std::string(const std::string& key)>;

    SettingsTable& real(const char* name, double S::*m, Range r, const char* doc) {
        return add(
            {name, SettingType::real, {}, range_text(r, false), doc, ""},
            [m](const S& s) { return nlohmann::json(s.*m); },
            [m, r](S& s, const nlohmann::json& v, const std::string& path) {
                const double x = json_double(v, path);
                if (!in_range(x, r)) throw InputError(path, "must be " + range_text(r, false) + " (got " + number_text(x) + ")");
                s.*m = x;
            });
    }
    template <class I>
    SettingsTable& integer(const char* name, I S::*m, long lo, long hi, const char* doc) {
        const Range r = closed(static_cast<double>(lo), static_cast<double>(hi));
        return add(
            {name, SettingType::integer, {}, range_text(r, true), doc, ""},
            [m](const S& s) { return nlohmann::json(s.*m); },
            [m, lo, hi](S& s, const nlohmann::json& v, const std::string& path) {
                s.*m = static_cast<I>(json_integer(v, path, lo, hi));
            });
    }
    SettingsTable& boolean(const char* name, bool S::*m, const char* doc) {
        return add(
            {name, SettingType::boolean, {}, "true or false", doc, ""}, [m](const S& s) { return nlohmann::json(s.*m); },
            [m](S& s, const nlohmann::json& v, const std::string& path) {
                if (!v.is_boolean()) throw InputError(path, std::string("must be true or false (got ") + v.type_name() + ")");
                s.*m = v.get<bool>();
            });
    }
    SettingsTable& choice(const char* name, std::string S::*m, std::vector<std::string> allowed, const char* doc) {
        return add(
            {name, SettingType::choice, {}, "one of " + name_list(allowed), doc, ""},
            [m](const S& s) { return nlohmann::json(s.*m); },
            [m, allowed](S& s, const nlohmann::json& v, const std::string& path) {
                if (!v.is_string()) throw InputError(path, std::string("must be a string (got ") + v.type_name() + ")");
                const std::string x = v.get<std::string>();
                for (const std::string& a : allowed)
                    if (a == x) {
                        s.*m = x;
                        return;
                    }
                throw InputError(path, "must be one of " + name_list(allowed) + " (got \"" + x + "\")" + did_you_mean(x, allowed));
            });
    }
    /// A list of numbers, each in r (empty: none given, as when absent).
    SettingsTable& real_list(const char* name, std::vector<double> S::*m, Range r, const char* doc) {
        return add(
            {name, SettingType::real_list, {}, "numbers " + range_text(r, false), doc, ""},
            [m](const S& s) { return nlohmann::json(s.*m); },
            [m, r](S& s, const nlohmann::json& v, const std::string& path) {
                if (!v.is_array()) throw InputError(path, "must be an array of numbers");
                std::vector<double> out;
                for (std::size_t i = 0; i < v.size(); ++i) {
                    const std::string p = path + "[" + std::to_string(i) + "]";
                    const double x = json_double(v[i], p);
                    if (!in_range(x, r)) throw InputError(p, "must be " + range_text(r, false) + " (got " + number_text(x) + ")");
                    out.push_back(x);
                }
                s.*m = std::move(out);
            });
    }
    /// Any setting through accessors (settings kept in a map, say).
    SettingsTable& entry(SettingInfo info, std::function<nlohmann::json(const S&)> get,
                         std::function<void(S&, const nlohmann::json&, const std::string&)> set) {
        return add(std::move(info), std::move(get), std::move(set));
    }
    /// Every setting of 'inner' (its checks too), reached through s.*sub.
    template <class T>
    SettingsTable& include(const SettingsTable<T>& inner, T S::*sub) {
        for (const auto& e : inner.entries()) {
            if (find(e.info.name)) throw std::logic_error("setting \"" + e.info.name + "\" is in the table twice");
            Entry f;
            f.info = e.info;
            f.get = [g = e.get, sub](const S& s) { return g(s.*sub); };
            f.set = [st = e.set, sub](S& s, const nlohmann::json& v, const std::string& p) { st(s.*sub, v, p); };
            if (e.applies) f.applies = [a = e.applies, sub](const S& s) { return a(s.*sub); };
            entries_.push_back(std::move(f));
        }
        for (const auto& c : inner.checks())
            checks_.push_back([c, sub](const S& s, const Path& path) { c(s.*sub, path); });
        return *this;
    }
    /// Every setting of another table of the same struct.
    SettingsTable& include(const SettingsTable& inner) {
        for (const auto& e : inner.entries()) {
            if (find(e.info.name)) throw std::logic_error("setting \"" + e.info.name + "\" is in the table twice");
            entries_.push_back(e);
        }
        for (const auto& c : inner.checks()) checks_.push_back(c);
        return *this;
    }
    /// The setting added last applies only where 'when' holds ('text' says where, for listings).
    SettingsTable& applies_when(std::function<bool(const S&)> when, const char* text) {
        entries_.back().applies = std::move(when);
        entries_.back().info.applies = text;
        return *this;
    }
    /// A rule over several settings, checked after parsing (throw InputError(path("key"), ...)).
    SettingsTable& check(std::function<void(const S&, const Path&)> rule) {
        checks_.push_back(std::move(rule));
        return *this;
    }

    /// Every setting with its default as 'defaults' has it (the struct's own by default).
    std::vector<SettingInfo> info(const S& defaults = S{}) const {
        std::vector<SettingInfo> v;
        for (const Entry& e : entries_) {
            SettingInfo i = e.info;
            i.default_value = e.get(defaults);
            v.push_back(std::move(i));
        }
        return v;
    }
    std::vector<std::string> names() const {
        std::vector<std::string> v;
        for (const Entry& e : entries_) v.push_back(e.info.name);
        return v;
    }

    /// Reads the settings of the object j into s (keys absent keep s's values). Strict: an
    /// unknown key, a wrong type or range, a setting given where it does not apply and a broken
    /// rule are InputErrors naming the setting under 'path'. 'given' (optional) receives the
    /// keys present. 'inapplicable_ok': a document droptort wrote itself (an older version
    /// wrote settings that did not apply), whose inapplicable settings are read and unused.
    S parse(const nlohmann::json& j, const std::string& path, S s = S{}, std::set<std::string>* given = nullptr,
            bool inapplicable_ok = false) const {
        if (!j.is_null() && !j.is_object())
            throw InputError(path, std::string("must be a JSON object (got ") + j.type_name() + ")");
        const Path at = [&path](const std::string& k) { return path.empty() ? k : path + "." + k; };
        std::set<std::string> present;
        if (j.is_object()) {
            for (auto it = j.begin(); it != j.end(); ++it) {
                const Entry* e = find(it.key());
                if (!e) {
                    const auto valid = names();
                    throw InputError(at(it.key()), "unknown setting" + did_you_mean(it.key(), valid) +
                                                       (valid.empty() ? " (this takes no settings)" : "; valid: " + name_list(valid)));
                }
                e->set(s, it.value(), at(it.key()));
                present.insert(it.key());
            }
        }
        for (const std::string& k : present) {
            const Entry* e = find(k);
            if (!inapplicable_ok && e->applies && !e->applies(s))
                throw InputError(at(k), "is not used with these settings (it applies only with " + e->info.applies +
                                           "): remove it");
        }
        for (const auto& c : checks_) c(s, at);
        if (given) *given = std::move(present);
        return s;
    }
    /// Every setting that applies, as parse() reads it back.
    nlohmann::json to_json(const S& s) const {
        nlohmann::json j = nlohmann::json::object();
        for (const Entry& e : entries_)
            if (!e.applies || e.applies(s)) j[e.info.name] = e.get(s);
        return j;
    }

    struct Entry {
        SettingInfo info;
        std::function<nlohmann::json(const S&)> get;
        std::function<void(S&, const nlohmann::json&, const std::string&)> set;
        std::function<bool(const S&)> applies;
    };
    const std::vector<Entry>& entries() const { return entries_; }
    const std::vector<std::function<void(const S&, const Path&)>>& checks() const { return checks_; }

private:
    SettingsTable& add(SettingInfo info, std::function<nlohmann::json(const S&)> get,
                       std::function<void(S&, const nlohmann::json&, const std::string&)> set) {
        if (find(info.name)) throw std::logic_error("setting \"" + info.name + "\" is in the table twice");
        entries_.push_back({std::move(info), std::move(get), std::move(set), nullptr});
        return *this;
    }
    const Entry* find(const std::string& name) const {
        for (const Entry& e : entries_)
            if (e.info.name == name) return &e;
        return nullptr;
    }

    std::vector<Entry> entries_;
    std::vector<std::function<void(const S&, const Path&)>> checks_;
};

}  // namespace droptort
