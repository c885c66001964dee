// droptort._droptort: the C++ side of `import droptort` (pybind11). Thin: every computation is
// the library's (the batch kernel, the generators, the exact porosity, the search session:
// python/search_bindings.cpp), or for sweep and compare the command line's own code path run
// in-process (experiments/cli/cli.hpp), so Python and the CLI give the same bits. Documents cross as JSON text (doubles round-trip exactly in
// both nlohmann-json and Python's json), bulk data as numpy arrays. The GIL is released while
// simulating or running a command; Ctrl-C is seen between chunks of work (simulate raises
// KeyboardInterrupt) or asks the command to stop with what it has (run_cli reports it).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <exception>
#include <future>
#include <memory>
#include <thread>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/media_generators.hpp"
#include "core/simulation.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/ctrl_c.hpp"
#include "python/binding_helpers.hpp"
#include "python/search_bindings.hpp"

namespace py = pybind11;
using namespace droptort;

namespace {

std::unique_ptr<tbb::global_control> thread_limit(int threads) {
    if (threads < 0) throw InputError("threads", "must be >= 1 (or None: all cores)");
    if (threads == 0) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 static_cast<std::size_t>(threads));
}

// Medium JSON in, the same medium validated with its measured porosity out.
std::string medium_normalize(const std::string& text) {
    return medium_to_json(medium_from_json(parse_json(text, "medium"), "medium")).dump();
}

std::string generate(double porosity, int count, double radius, double radius_max,
                     bool non_overlapping, double gap, double width, double height, bool periodic_x,
                     std::uint64_t seed) {
    MediumSpec s;
    s.overlapping = !non_overlapping;
    if (count >= 0) {
        s.grain_count = count;
    } else {
        s.porosity = porosity;
    }
    s.radius = radius;
    s.radius_max = radius_max;
    s.gap_factor = gap;
    s.domain.width = width;
    s.domain.height = height;
    s.domain.periodic_x = periodic_x;
    s.seed = seed;
    s.validate();
    Medium m;
    {
        py::gil_scoped_release release;
        m = generate_medium(s);
    }
    return medium_to_json(m).dump();
}

std::string default_params() {
    return params_to_json(SimParams{}).dump();
}

// simulate_droplets (the batch kernel without recordings) over x0, in chunks so that Ctrl-C
// and the progress callback are seen between them; each droplet's result depends only on
// its own start, so chunking changes no bit.
py::dict simulate(const std::string& medium_json,
                  py::array_t<double, py::array::c_style | py::array::forcecast> x0,
                  const std::string& params_json, bool record_path, int threads, long chunk,
                  const py::object& progress) {
    const Medium m = medium_from_json(parse_json(medium_json, "medium"), "medium");
    const SimParams p = params_from_json(parse_json(params_json, "params"), SimParams{}, "params");
    if (x0.ndim() != 1) throw InputError("x0", "must be a 1-d array of start x");
    const std::vector<double> xs(x0.data(), x0.data() + x0.size());
    for (double x : xs)
        if (!std::isfinite(x) || x < 0.0 || x > m.domain.width)
            throw InputError("x0",
                             "every start must be in [0, width] (got " + std::to_string(x) + ")");
    if (chunk < 1) throw InputError("chunk", "must be >= 1");
    const auto limit = thread_limit(threads);

    SimOptions opt;
    opt.record_path = record_path;
    std::vector<DropletResult> res;
    res.reserve(xs.size());
    const std::size_t n = xs.size(), step = static_cast<std::size_t>(chunk);
    double kernel_seconds = 0.0;  // inside simulate_droplets: the rest is this binding's overhead
    for (std::size_t begin = 0; begin < n; begin += step) {
        const std::size_t len = std::min(step, n - begin);
        std::vector<DropletResult> part;
        {
            py::gil_scoped_release release;
            const auto t0 = std::chrono::steady_clock::now();
            part = simulate_droplets(m, p, std::span<const double>(xs.data() + begin, len), opt);
            kernel_seconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        for (DropletResult& r : part) res.push_back(std::move(r));
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C: KeyboardInterrupt
        if (!progress.is_none()) progress(res.size(), n);
    }

    std::vector<double> t(n), len(n), time(n), xstart(n);
    std::vector<std::int8_t> status(n);
    std::vector<std::int64_t> steps(n), clamps(n), offsets(n + 1, 0);
    std::vector<std::int32_t> touched;
    py::list reasons;
    for (std::size_t i = 0; i < n; ++i) {
        const DropletResult& r = res[i];
        t[i] = r.tortuosity;
        len[i] = r.path_length;
        time[i] = r.sim_time;
        xstart[i] = r.x0;
        status[i] = static_cast<std::int8_t>(r.status);
        steps[i] = r.steps;
        clamps[i] = r.pressure_clamps;
        touched.insert(touched.end(), r.touched_grains.begin(), r.touched_grains.end());
        offsets[i + 1] = static_cast<std::int64_t>(touched.size());
        reasons.append(r.reason);
    }
    py::dict d;
    d["tortuosity"] = to_array(t);
    d["status_code"] = to_array(status);
    d["steps"] = to_array(steps);
    d["sim_time"] = to_array(time);
    d["path_length"] = to_array(len);
    d["pressure_clamps"] = to_array(clamps);
    d["x0"] = to_array(xstart);
    d["touched_flat"] = to_array(touched);
    d["touched_offsets"] = to_array(offsets);
    d["reason"] = reasons;
    d["porosity"] = m.porosity;
    d["kernel_seconds"] = kernel_seconds;
    if (record_path) {
        py::list paths, rings;
        for (const DropletResult& r : res) {
            py::array_t<double> a({static_cast<py::ssize_t>(r.path.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < r.path.size(); ++k) {
                w(k, 0) = r.path[k].t;
                w(k, 1) = r.path[k].x;
                w(k, 2) = r.path[k].y;
            }
            paths.append(a);
            py::array_t<double> ring({static_cast<py::ssize_t>(r.ring_x.size()), py::ssize_t{2}});
            auto q = ring.mutable_unchecked<2>();
            for (std::size_t k = 0; k < r.ring_x.size(); ++k) {
                q(k, 0) = r.ring_x[k];
                q(k, 1) = r.ring_y[k];
            }
            rings.append(ring);
        }
        d["paths"] = paths;
        d["rings"] = rings;
    }
    return d;
}

// Runs `droptort <args>` in-process on a worker thread with the GIL released. The calling
// (main) thread wakes every poll_seconds: it runs Python's signal handlers and then
// poll() (progress; it may raise to stop). A KeyboardInterrupt, or any exception from poll,
// asks the command to stop after the work in flight (as the CLI's first Ctrl-C does); the
// command still writes what it has. Returns (exit code, stopped by Ctrl-C); an exception from
// poll other than KeyboardInterrupt is re-raised once the command has finished.
py::tuple run_cli_hosted(const std::vector<std::string>& args, const py::object& poll,
                         double poll_seconds) {
    struct sigaction python_sigint {};
    sigaction(SIGINT, nullptr, &python_sigint);
    set_ctrl_c_hosted(true);
    std::future<int> done =
        std::async(std::launch::async, [args] { return run_cli(args, CliErrors::raise); });
    bool interrupted = false;
    std::unique_ptr<py::error_already_set>
        poll_error;  // from poll(), raised after the command returns
    const auto wait = std::chrono::duration<double>(std::max(0.01, poll_seconds));
    for (;;) {
        bool finished;
        {
            py::gil_scoped_release release;
            finished = done.wait_for(wait) == std::future_status::ready;
        }
        if (finished) break;
        if (PyErr_CheckSignals() != 0) {
            if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
                PyErr_Clear();
                interrupted = true;
            } else if (!poll_error) {
                poll_error = std::make_unique<py::error_already_set>();  // fetches the error
            } else {
                PyErr_Clear();
            }
        }
        if (!poll.is_none() && !poll_error && !interrupted) {
            try {
                poll();
            } catch (py::error_already_set& e) {
                if (e.matches(PyExc_KeyboardInterrupt))
                    interrupted = true;
                else
                    poll_error = std::make_unique<py::error_already_set>(std::move(e));
            }
        }
        // Repeated: the command clears the flag when its run starts (install_ctrl_c).
        if (interrupted || poll_error) request_ctrl_c_stop();
    }
    set_ctrl_c_hosted(false);
    sigaction(SIGINT, &python_sigint, nullptr);  // the command reset SIGINT to the default
    int code;
    {
        py::gil_scoped_release release;
        code = done.get();  // rethrows the command's exception (InputError -> ValueError)
    }
    if (poll_error) throw py::error_already_set(std::move(*poll_error));
    if (!poll.is_none()) poll();  // the final state
    return py::make_tuple(code, interrupted);
}

}  // namespace

PYBIND11_MODULE(_droptort, m) {
    m.doc() = "droptort's C++ core (use the droptort package)";
    static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            py::object err = py::handle(input_error.ptr())(e.what());
            err.attr("field") = e.field();
            err.attr("problem") = e.problem();
            PyErr_SetObject(input_error.ptr(), err.ptr());
        }
    });
    m.def("version", &version_string);
    m.def("default_params", &default_params);
    m.def("medium_normalize", &medium_normalize, py::arg("medium_json"));
    m.def("generate", &generate, py::arg("porosity"), py::arg("count"), py::arg("radius"),
          py::arg("radius_max"), py::arg("non_overlapping"), py::arg("gap"), py::arg("width"),
          py::arg("height"), py::arg("periodic_x"), py::arg("seed"));
    m.def("simulate", &simulate, py::arg("medium_json"), py::arg("x0"), py::arg("params_json"),
          py::arg("record_path"), py::arg("threads"), py::arg("chunk"), py::arg("progress"));
    m.def("run_cli", &run_cli_hosted, py::arg("args"), py::arg("poll") = py::none(),
          py::arg("poll_seconds") = 0.2);
    bind_search(m);
}
