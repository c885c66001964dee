#pragma once
// A search's folder, as `droptort search --out DIR` and droptort.search(out=DIR) keep it:
//   config.json       the resolved config (droptort.search/1, its medium inline): what --resume runs
//   checkpoint.jsonl  a header line, then one evaluation record per line, flushed as it is made
//   trace.csv         one row per evaluation in search order (trace.csv.partial while it runs)
//   best.json         droptort.best/1: the best layout, its held-out report, the settings
//   best.png          the best layout with the paths of held-out starts
//   accepted.png      the paper's Fig. 6: the middle start's path in earlier accepted layouts
//   archive.json/.png a quality-diversity optimizer's archive
// Every file but the checkpoint and the trace in progress is written atomically, so a killed
// run leaves either the old file or the new one, never half of one.
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "core/medium.hpp"
#include "search/eval_record.hpp"
#include "search/search_config.hpp"
#include "search/search_session.hpp"

namespace droptort {

// The config saved in 'out' for --resume; InputError("--resume", ...) when there is none.
SearchConfig saved_search_config(const std::filesystem::path& out);

// Unless 'given' is the saved search (its medium and budget aside: a resume may extend the
// budget), InputError(what, "differs from the saved search at <path> (saved x, given y)" + hint).
void check_same_search(const SearchConfig& saved, const SearchConfig& given, const std::string& what,
                       const std::string& hint);
// Unless the media hold the same grains in the same domain, InputError(what, "gives another
// medium than the saved search's" + hint).
void check_same_medium(const Medium& saved, const Medium& given, const std::string& what, const std::string& hint);

class SearchFolder {
public:
    // A new search in 'out' (InputError "--out" if it holds one), or with 'resume' the one it
    // holds (InputError "--resume" if it holds none).
    SearchFolder(std::filesystem::path out, bool resume);
    ~SearchFolder();
    SearchFolder(const SearchFolder&) = delete;
    SearchFolder& operator=(const SearchFolder&) = delete;

    const std::filesystem::path& path() const { return out_; }
    // Writes config.json from the session's resolved config and opens the checkpoint and the
    // trace; returns the checkpoint's records (to pass to session.resume()).
    std::vector<EvalRecord> open(const SearchSession& session);
    // Hooks that write trace.csv and checkpoint.jsonl, then call 'also''s.
    SearchHooks hooks(SearchHooks also = {});
    // best.json, best.png, accepted.png (and an archive's files), then trace.csv.
    void finish(const SearchSession& session, const SearchOutcome& o);
    // Ends a search that found nothing feasible: trace.csv is kept for the diagnosis.
    void abandon();

private:
    void close_streams();

    std::filesystem::path out_;
    bool resume_;
    std::FILE* checkpoint_ = nullptr;
    std::FILE* trace_ = nullptr;
    std::mutex checkpoint_mutex_;
};

// The held-out report as the command line prints it, one line per level.
std::string held_out_lines(const std::vector<RobustnessLevel>& levels);

}  // namespace droptort
