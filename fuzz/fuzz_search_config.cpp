// droptort.search/1 (experiments/search_config): the config, its inline medium and the
// optimizer settings as `droptort search` reads them (a medium given as a file name is not
// opened).
#include "search/search_config.hpp"
#include "fuzz_json.hpp"
#include "search/registry.hpp"

DROPTORT_FUZZ_JSON(j, {
    const droptort::SearchConfig c = droptort::search_config_from_json(j, "config");
    droptort::make_optimizer(c.optimizer, c.optimizer_settings);
    if (c.medium.is_object()) droptort::resolve_medium(c);
    (void)droptort::search_config_to_json(c).dump();
})
