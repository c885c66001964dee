// droptort._droptort's search side: the library's search session, a problem object for outside
// optimizers, and Python-defined optimizers run under droptort's evaluator. No argv and no
// temporary files: configs cross as JSON text (doubles round-trip exactly), candidates and
// traces as numpy arrays. The GIL is released whenever droptort simulates; the calling thread
// keeps Python's signals and the progress callback while a session runs on a worker thread.
#include "python/search_bindings.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <optional>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "experiments/search/search_folder.hpp"
#include "objectives/search_objective.hpp"
#include "python/binding_helpers.hpp"
#include "search/eval_record.hpp"
#include "search/evaluator.hpp"
#include "search/registry.hpp"
#include "search/search_config.hpp"
#include "search/search_session.hpp"

namespace py = pybind11;

namespace droptort {

namespace {

py::object json_to_py(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
nlohmann::json py_to_json(const py::handle& o, const std::string& what) {
    return parse_json(py::module_::import("json").attr("dumps")(o).cast<std::string>(), what);
}

// Rows of candidates from a 2-d array (n, d) or a 1-d array (one candidate), checked against d.
std::vector<std::vector<double>> candidates_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                               std::size_t d) {
    if (a.ndim() != 1 && a.ndim() != 2) throw InputError("x", "must be a 1-d candidate or a 2-d array of candidates");
    const std::size_t n = a.ndim() == 1 ? 1 : static_cast<std::size_t>(a.shape(0));
    const std::size_t cols = static_cast<std::size_t>(a.ndim() == 1 ? a.shape(0) : a.shape(1));
    if (cols != d)
        throw InputError("x", "a candidate has " + std::to_string(d) + " coordinates (got " + std::to_string(cols) + ")");
    std::vector<std::vector<double>> out(n);
    const double* p = a.data();
    for (std::size_t i = 0; i < n; ++i) out[i].assign(p + i * d, p + (i + 1) * d);
    return out;
}

py::dict evaluation_dict(const Evaluation& e) {
    py::dict d;
    d["value"] = e.value;
    d["fitness"] = e.fitness;
    d["feasible"] = e.feasible;
    d["status"] = e.status;
    d["tortuosity"] = e.tortuosity;
    d["porosity"] = e.porosity;
    d["violation"] = e.violation;
    d["stuck_fraction"] = e.stuck_fraction;
    d["failed"] = e.failed;
    d["steps"] = e.steps;
    d["touched_grains"] = to_array(e.touched_grains);
    return d;
}

py::dict space_dict(const SearchSpace& s) {
    py::dict d;
    d["lower"] = to_array(s.lower);
    d["upper"] = to_array(s.upper);
    d["start"] = to_array(s.start);
    std::vector<std::int8_t> periodic(s.periodic.begin(), s.periodic.end());
    d["periodic"] = to_array(periodic);
    d["grain"] = to_array(s.grain);
    d["axis"] = to_array(s.axis);
    return d;
}

// One trace column: a numpy array of the field's type (text as an array of str, a list of
// grains as a list of arrays).
template <class T>
py::object column(const std::vector<EvalRecord>& rows, const std::function<const T&(const EvalRecord&)>& get) {
    if constexpr (std::is_same_v<T, std::string>) {
        py::list l;
        for (const EvalRecord& r : rows) l.append(get(r));
        return py::module_::import("numpy").attr("array")(l, "str");
    } else if constexpr (std::is_same_v<T, std::vector<int>>) {
        py::list l;
        for (const EvalRecord& r : rows) l.append(to_array(get(r)));
        return l;
    } else if constexpr (std::is_same_v<T, bool>) {
        std::vector<std::uint8_t> v;
        for (const EvalRecord& r : rows) v.push_back(get(r));
        return to_array(v).attr("astype")("bool");
    } else {
        std::vector<T> v;
        for (const EvalRecord& r : rows) v.push_back(get(r));
        return to_array(v);
    }
}

// The trace as columns named as trace.csv's, every field of the record schema
// (search/eval_record_fields.inl) but the replay flag.
py::dict trace_columns(const std::vector<EvalRecord>& rows) {
    py::dict d;
#define DROPTORT_RECORD_FIELD(name, key, type, member, csv, doc)                                  \
    if (std::string(#name) != "replayed")                                                         \
        d[#name] = column<type>(rows, [](const EvalRecord& r) -> const type& { return r.member; });
#include "search/eval_record_fields.inl"
    return d;
}

// The evaluator as a Python optimizer sees it, valid while its run() runs.
class PyEvaluator {
public:
    explicit PyEvaluator(Evaluator* ev) : ev_(ev) {}
    Evaluator& ev() const {
        if (!ev_) throw std::runtime_error("this evaluator belongs to a search that has ended");
        return *ev_;
    }
    void end() { ev_ = nullptr; }

    py::list evaluate(const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
        const auto batch = candidates_of(x, ev().space().size());
        std::vector<std::optional<Evaluation>> results;
        {
            py::gil_scoped_release release;
            results = ev().evaluate(batch);
        }
        py::list out;
        for (const auto& r : results) out.append(r ? py::object(evaluation_dict(*r)) : py::none());
        return out;
    }
    py::object evaluate_start() {
        std::optional<Evaluation> e;
        {
            py::gil_scoped_release release;
            e = ev().evaluate_start();
        }
        return e ? py::object(evaluation_dict(*e)) : py::none();
    }
    py::object best() const {
        const auto& b = ev().best();
        if (!b) return py::none();
        return py::make_tuple(to_array(b->layout), evaluation_dict(b->e), b->index);
    }

private:
    Evaluator* ev_;
};

// A Python object with run(evaluator, seed) (and optionally name, settings()) as an Optimizer.
class PyOptimizer final : public Optimizer {
public:
    explicit PyOptimizer(py::object obj) : obj_(std::move(obj)) {
        if (!py::hasattr(obj_, "run")) throw InputError("optimizer", "a Python optimizer needs a run(evaluator, seed) method");
        py::object n = py::getattr(obj_, "name", py::none());
        if (PyCallable_Check(n.ptr())) n = n();
        name_ = n.is_none() ? py::str(py::type::handle_of(obj_).attr("__name__")).cast<std::string>() : py::str(n).cast<std::string>();
        py::object s = py::getattr(obj_, "settings", py::none());
        if (PyCallable_Check(s.ptr())) s = s();
        settings_ = s.is_none() ? nlohmann::json::object() : py_to_json(s, "optimizer.settings()");
        if (!settings_.is_object()) throw InputError("optimizer.settings()", "must return a dict");
    }
    ~PyOptimizer() override {
        py::gil_scoped_acquire gil;
        obj_ = py::object();
    }
    void run(Evaluator& ev, std::uint64_t seed) override {
        py::gil_scoped_acquire gil;
        auto proxy = std::make_shared<PyEvaluator>(&ev);
        py::object handle = py::cast(proxy);
        try {
            obj_.attr("run")(handle, seed);
        } catch (...) {
            proxy->end();
            throw;
        }
        proxy->end();
    }
    std::string name() const override { return name_; }
    nlohmann::json settings() const override { return settings_; }

private:
    py::object obj_;
    std::string name_;
    nlohmann::json settings_;
};

py::dict progress_dict(const SearchProgress& p) {
    py::dict d;
    d["evaluations"] = p.evaluations;
    d["failed"] = p.failed;
    d["resumed"] = p.resumed;
    d["best"] = std::isnan(p.best) ? py::object(py::none()) : py::object(py::float_(p.best));
    d["seconds"] = p.seconds;
    d["total"] = p.max_evaluations;
    d["max_seconds"] = p.max_seconds;
    d["cpu_seconds"] = p.cpu_seconds;
    d["max_cpu_seconds"] = p.max_cpu_seconds;
    return d;
}

// A search session with its optional folder, run from Python.
class PySession {
public:
    PySession(const std::string& config_json, const std::string& medium_json, py::object optimizer,
              const std::string& out, bool resume) {
        const SearchConfig c = search_config_from_json(parse_json(config_json, "config"), "config");
        Medium start = medium_json.empty() ? resolve_medium(c) : medium_from_json(parse_json(medium_json, "medium"), "medium");
        std::unique_ptr<Optimizer> plug;
        if (!optimizer.is_none()) plug = std::make_unique<PyOptimizer>(optimizer);
        if (resume && !out.empty()) {
            // The search saved in 'out' must be this one (the budget aside).
            const SearchConfig saved = saved_search_config(out);
            check_same_medium(resolve_medium(saved), start, "medium", " (resume continues the saved search)");
            SearchConfig given = c;
            if (plug) {
                given.optimizer = plug->name();
                given.optimizer_settings = plug->settings();
            }
            check_same_search(saved, given, "config", " (resume may change only evaluations, seconds and cpu_seconds)");
        }
        session_ = std::make_unique<SearchSession>(c, std::move(start), std::move(plug));
        if (!out.empty()) {
            folder_ = std::make_unique<SearchFolder>(out, resume);
            session_->resume(folder_->open(*session_));
        }
        SearchHooks mine;
        mine.trace = [this](const EvalRecord& r) { trace_.push_back(r); };
        session_->set_hooks(folder_ ? folder_->hooks(std::move(mine)) : std::move(mine));
    }

    std::string config_json() const {
        nlohmann::json j = search_config_to_json(session_->config());
        j["medium"] = medium_to_json(session_->start());
        return j.dump();
    }
    py::dict space() const { return space_dict(session_->objective().space()); }
    py::dict progress() const { return progress_dict(session_->progress()); }
    void request_stop() { session_->request_stop(); }

    // Runs the session on a worker thread; here, every poll_seconds: Python's signal handlers
    // (Ctrl-C asks the search to stop after the batch in flight) and callback(progress) (False
    // stops it too). Returns the outcome as a dict.
    py::dict run(const py::object& callback, double poll_seconds) {
        bool interrupted = false, stopped_by_callback = false;
        std::unique_ptr<py::error_already_set> callback_error;
        std::future<SearchOutcome> done;
        {
            py::gil_scoped_release release;
            done = std::async(std::launch::async, [this] { return session_->run(); });
        }
        const auto wait = std::chrono::duration<double>(std::max(0.01, poll_seconds));
        for (;;) {
            bool finished;
            {
                py::gil_scoped_release release;
                finished = done.wait_for(wait) == std::future_status::ready;
            }
            if (PyErr_CheckSignals() != 0) {
                if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
                    PyErr_Clear();
                    interrupted = true;
                } else if (!callback_error) {
                    callback_error = std::make_unique<py::error_already_set>();
                } else {
                    PyErr_Clear();
                }
            }
            if (!callback.is_none() && !callback_error && !interrupted) {
                try {
                    py::object r = callback(progress());
                    if (!r.is_none() && !r.cast<bool>()) stopped_by_callback = true;
                } catch (py::error_already_set& e) {
                    if (e.matches(PyExc_KeyboardInterrupt)) interrupted = true;
                    else callback_error = std::make_unique<py::error_already_set>(std::move(e));
                }
            }
            if (interrupted || stopped_by_callback || callback_error) session_->request_stop();
            if (finished) break;
        }
        SearchOutcome o;
        {
            py::gil_scoped_release release;
            o = done.get();  // judging errors propagate
        }
        if (folder_) {
            if (o.best) folder_->finish(*session_, o);
            else folder_->abandon();
        }
        if (callback_error) throw py::error_already_set(std::move(*callback_error));
        if (o.error) std::rethrow_exception(o.error);
        py::dict d;
        d["best"] = json_to_py(session_->best_json(o));
        d["found"] = o.best.has_value();
        d["layout"] = to_array(o.best_layout);
        d["trace"] = trace_columns(trace_);
        d["interrupted"] = interrupted;
        d["stopped"] = stopped_by_callback;
        d["middle_path"] = path_array(o.middle.path);
        return d;
    }

    static py::array_t<double> path_array(const std::vector<PathPoint>& path) {
        py::array_t<double> a({static_cast<py::ssize_t>(path.size()), py::ssize_t{3}});
        auto w = a.mutable_unchecked<2>();
        for (std::size_t k = 0; k < path.size(); ++k) {
            w(k, 0) = path[k].t;
            w(k, 1) = path[k].x;
            w(k, 2) = path[k].y;
        }
        return a;
    }

private:
    std::unique_ptr<SearchSession> session_;
    std::unique_ptr<SearchFolder> folder_;
    std::vector<EvalRecord> trace_;
};

// The objective of a search config as a problem for outside optimizers (scipy, cma, ...): its
// box, one call and a batch call, counted and traced by droptort's evaluator, so its values are
// the evaluations `droptort search` makes of the same candidates, bit for bit.
class PyProblem {
public:
    PyProblem(const std::string& config_json, const std::string& medium_json, long max_evaluations) {
        config_ = search_config_from_json(parse_json(config_json, "config"), "config");
        start_ = medium_json.empty() ? resolve_medium(config_) : medium_from_json(parse_json(medium_json, "medium"), "medium");
        if (start_.grains.empty()) throw InputError("medium", "has no grains to move");
        config_.params.validate();
        config_.objective.validate();
        config_.encoding.validate(static_cast<int>(start_.grains.size()));
        space_ = std::make_unique<SearchObjective>(start_, config_.params, config_.objective, config_.seed,
                                                   config_.restrict_distance, config_.encoding);
        Budget b;
        b.max_evaluations = max_evaluations > 0 ? max_evaluations : kUnlimitedEvaluations;
        b.cancel = &stop_;
        ev_ = std::make_unique<Evaluator>(space_->objective(), b);
        ev_->set_sink([this](const EvalRecord& r) { trace_.push_back(r); });
    }

    py::dict space() const { return space_dict(space_->objective().space()); }
    std::size_t dimension() const { return space_->objective().space().size(); }

    // Fitness (what optimizers maximise) of each candidate, evaluated in parallel with the GIL
    // released; NaN past the budget.
    py::array_t<double> batch(const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
        const auto cands = candidates_of(x, dimension());
        std::vector<std::optional<Evaluation>> results;
        {
            py::gil_scoped_release release;
            const auto t0 = std::chrono::steady_clock::now();
            results = ev_->evaluate(cands);
            evaluator_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        std::vector<double> f(results.size(), NAN);
        for (std::size_t i = 0; i < results.size(); ++i)
            if (results[i]) f[i] = results[i]->fitness;
        return to_array(f);
    }
    py::object evaluate(const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
        const auto cands = candidates_of(x, dimension());
        if (cands.size() != 1) throw InputError("x", "evaluate takes one candidate (batch takes several)");
        std::optional<Evaluation> e;
        {
            py::gil_scoped_release release;
            const auto t0 = std::chrono::steady_clock::now();
            e = ev_->evaluate(cands.front());
            evaluator_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        return e ? py::object(evaluation_dict(*e)) : py::none();
    }
    py::dict trace() const { return trace_columns(trace_); }
    long count() const { return ev_->count(); }
    double evaluator_seconds() const { return evaluator_seconds_; }
    py::object best() const {
        const auto& b = ev_->best();
        if (!b) return py::none();
        return py::make_tuple(to_array(b->layout), evaluation_dict(b->e), b->index);
    }
    // The medium of a candidate (its grain layout, x wrapped and y reflected), as JSON.
    std::string medium_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& x) const {
        const auto cands = candidates_of(x, dimension());
        Medium m = with_layout(start_, space_->full_layout(cands.front()));
        m.porosity = measured_porosity(m);
        m.generator.kind = "search";
        return medium_to_json(m).dump();
    }
    std::string config_json() const {
        nlohmann::json j = search_config_to_json(config_);
        j["medium"] = medium_to_json(start_);
        return j.dump();
    }

private:
    SearchConfig config_;
    Medium start_;
    std::unique_ptr<SearchObjective> space_;
    std::atomic<bool> stop_{false};
    std::unique_ptr<Evaluator> ev_;
    std::vector<EvalRecord> trace_;
    double evaluator_seconds_ = 0.0;
};

}  // namespace

void bind_search(py::module_& m) {
    m.def("optimizer_specs", [] {
        nlohmann::json a = nlohmann::json::array();
        for (const OptimizerSpec& s : optimizer_specs()) a.push_back(optimizer_spec_to_json(s));
        return json_to_py(a);
    });
    m.def("record_fields", [] { return json_to_py(record_fields_to_json()); });
    m.def(
        "resolve_config",
        [](const std::string& config_json) {
            SearchConfig c = search_config_from_json(parse_json(config_json, "config"), "config");
            resolve_optimizer_settings(c);
            return search_config_to_json(c).dump();
        },
        py::arg("config_json"));

    m.def(
        "held_out",
        [](const std::string& medium_json, const std::string& params_json, const std::string& robustness_json,
           std::uint64_t seed) {
            const Medium m = medium_from_json(parse_json(medium_json, "medium"), "medium");
            const SimParams p = params_from_json(parse_json(params_json, "params"), SimParams{}, "params");
            const RobustnessSettings s = robustness_settings_from_json(parse_json(robustness_json, "robustness"), "robustness");
            std::vector<RobustnessLevel> levels;
            {
                py::gil_scoped_release release;
                levels = held_out_robustness(m, p, s, seed);
            }
            return robustness_to_json(levels).dump();
        },
        py::arg("medium_json"), py::arg("params_json"), py::arg("robustness_json"), py::arg("seed"));

    // TBB's thread count while the returned object lives (or until release()).
    struct ThreadLimit {
        std::unique_ptr<tbb::global_control> limit;
        void release() { limit.reset(); }
    };
    py::class_<ThreadLimit>(m, "ThreadLimit").def("release", &ThreadLimit::release);
    m.def(
        "thread_limit",
        [](int threads) {
            if (threads < 1) throw InputError("threads", "must be an integer >= 1 (or None: all cores)");
            auto t = std::make_unique<ThreadLimit>();
            t->limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                             static_cast<std::size_t>(threads));
            return t;
        },
        py::arg("threads"));

    py::class_<PyEvaluator, std::shared_ptr<PyEvaluator>>(
        m, "Evaluator",
        "droptort's evaluator as a Python optimizer's run(evaluator, seed) receives it: evaluate(X) a batch (rows are "
        "candidates; evaluated in parallel, GIL released; None past the budget), evaluate_start(), stopped, remaining, "
        "count, seconds, best, space (lower, upper, start, periodic, grain, axis). Valid while run() runs.")
        .def("evaluate", &PyEvaluator::evaluate, py::arg("x"))
        .def("evaluate_start", &PyEvaluator::evaluate_start)
        .def_property_readonly("stopped", [](const PyEvaluator& e) { return e.ev().stopped(); })
        .def_property_readonly("remaining", [](const PyEvaluator& e) { return e.ev().remaining(); })
        .def_property_readonly("count", [](const PyEvaluator& e) { return e.ev().count(); })
        .def_property_readonly("seconds", [](const PyEvaluator& e) { return e.ev().elapsed(); })
        .def_property_readonly("best", &PyEvaluator::best)
        .def_property_readonly("space", [](const PyEvaluator& e) { return space_dict(e.ev().space()); });

    py::class_<PySession>(m, "Session",
                          "A search session of the library (use droptort.search): config and medium in, outcome out.")
        .def(py::init<const std::string&, const std::string&, py::object, const std::string&, bool>(),
             py::arg("config_json"), py::arg("medium_json"), py::arg("optimizer"), py::arg("out"), py::arg("resume"))
        .def("run", &PySession::run, py::arg("callback"), py::arg("poll_seconds"))
        .def("progress", &PySession::progress)
        .def("request_stop", &PySession::request_stop)
        .def("config_json", &PySession::config_json)
        .def("space", &PySession::space);

    py::class_<PyProblem>(m, "Problem",
                          "droptort's objective for outside optimizers (use droptort.Problem): batch(X), evaluate(x), trace, "
                          "best; counted and traced by droptort's evaluator.")
        .def(py::init<const std::string&, const std::string&, long>(), py::arg("config_json"), py::arg("medium_json"),
             py::arg("max_evaluations"))
        .def("batch", &PyProblem::batch, py::arg("x"))
        .def("evaluate", &PyProblem::evaluate, py::arg("x"))
        .def("trace", &PyProblem::trace)
        .def("best", &PyProblem::best)
        .def("medium_of", &PyProblem::medium_of, py::arg("x"))
        .def("config_json", &PyProblem::config_json)
        .def("space", &PyProblem::space)
        .def_property_readonly("count", &PyProblem::count)
        .def_property_readonly("evaluator_seconds", &PyProblem::evaluator_seconds);
}

}  // namespace droptort
