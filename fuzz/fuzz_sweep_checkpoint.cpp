// A whole sweep checkpoint.jsonl as a resumed sweep reads it (experiments/sweep
// read_sweep_checkpoint), against a small config: 2 porosities x 3 media x 2 droplets.
#include "experiments/sweep/sweep.hpp"
#include "fuzz_json.hpp"

namespace {
droptort::SweepConfig config() {
    droptort::SweepConfig c;
    c.porosities = {0.6, 0.8};
    c.media = 3;
    c.droplets = 2;
    return c;
}
}  // namespace

DROPTORT_FUZZ_FILE(path, {
    static const droptort::SweepConfig c = config();
    const auto outcomes = droptort::read_sweep_checkpoint(c, path);
    droptort::summarise(c, outcomes);
})
