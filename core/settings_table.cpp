#include "core/settings_table.hpp"

namespace droptort {

std::string setting_type_name(SettingType t) {
    switch (t) {
        case SettingType::real: return "number";
        case SettingType::integer: return "integer";
        case SettingType::boolean: return "boolean";
        case SettingType::choice: return "choice";
        case SettingType::text: return "text";
        case SettingType::real_list: return "list of numbers";
    }
    return "?";
}

nlohmann::json setting_info_to_json(const SettingInfo& s) {
    nlohmann::json j = {{"name", s.name},       {"type", setting_type_name(s.type)}, {"default", s.default_value},
                        {"range", s.range},     {"doc", s.doc}};
    if (!s.applies.empty()) j["applies"] = s.applies;
    return j;
}

bool in_range(double v, const Range& r) {
    if (!std::isfinite(v)) return false;
    const bool above = r.lo_open ? v > r.lo : v >= r.lo;
    const bool below = r.hi_open ? v < r.hi : v <= r.hi;
    return above && below;
}

std::string range_text(const Range& r, bool integer) {
    auto num = [integer](double v) {
        if (integer && std::abs(v) < 9e15) return std::to_string(static_cast<long long>(v));
        return number_text(v);
    };
    const bool no_lo = std::isinf(r.lo), no_hi = std::isinf(r.hi);
    std::string s = integer ? "an integer " : "";
    if (no_lo && no_hi) return integer ? "an integer" : "any finite number";
    if (no_hi) return s + (r.lo_open ? "> " : ">= ") + num(r.lo);
    if (no_lo) return s + (r.hi_open ? "< " : "<= ") + num(r.hi);
    return s + "in " + (r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) + (r.hi_open ? ")" : "]");
}

}  // namespace droptort
