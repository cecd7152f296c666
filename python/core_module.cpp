// ehmsph._core: the engine as a Python extension (pybind11). A view of the same Simulation the
// command line runs: the same stepper, stages and output folder; the fields of the field
// store as NumPy arrays. The Python package (python/ehmsph/__init__.py) adds the parts that
// are plain Python: the history as arrays, temporary folders, sweeps, figures.
#include "ehm/config/scenario.hpp"
#include "ehm/config/schema.hpp"
#include "ehm/core/error.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/sim/simulation.hpp"

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <limits>
#include <optional>

namespace py = pybind11;

namespace {

// An ehm::Scenario the Python objects share (a Simulation copies it).
struct ScenarioHandle {
    std::shared_ptr<const ehm::Scenario> scenario;
};

ScenarioHandle load(const std::string &path_or_text, bool is_text, const std::string &name,
                    const std::vector<std::string> &overrides) {
    if (is_text)
        return {std::make_shared<const ehm::Scenario>(
            ehm::load_scenario_text(path_or_text, name, overrides))};
    return {std::make_shared<const ehm::Scenario>(ehm::load_scenario(path_or_text, overrides))};
}

// Rows x components as a NumPy array: (n,) scalars, (n, 3) vectors, (n, 3, 3) tensors.
py::array_t<double> to_array(ehm::ParticleValues v) {
    const auto rows = static_cast<py::ssize_t>(v.values.size() / std::max(1, v.components));
    std::vector<py::ssize_t> shape{rows};
    if (v.components == 3)
        shape.push_back(3);
    else if (v.components == 9)
        shape.insert(shape.end(), {3, 3});
    else if (v.components != 1)
        shape.push_back(v.components);
    py::array_t<double> a(shape);
    std::copy(v.values.begin(), v.values.end(), a.mutable_data());
    return a;
}

py::object to_python(const nlohmann::json &j) {
    return py::module_::import("json").attr("loads")(j.dump());
}

ehm::RunOptions run_options(const std::string &out, int threads, bool quiet, bool force,
                            bool resume) {
    ehm::RunOptions o;
    o.out = out;
    o.threads = threads;
    o.quiet = quiet;
    o.force = force;
    o.resume = resume;
    return o;
}

// Steps in blocks of `every` with the GIL released; between blocks the callback (with the
// GIL). SIGINT and SIGTERM are watched for the whole call, so Ctrl-C during a callback also
// ends the run after the next step, with a checkpoint, as Interrupted (KeyboardInterrupt).
py::object run_blocks(ehm::Simulation &sim, std::optional<double> until, long every,
                      const std::optional<py::function> &callback, py::object self) {
    ehm::InterruptWatch watch;
    every = std::max(1L, every);
    while (!sim.finished() && (!until || sim.time() < *until * (1 - 1e-12))) {
        {
            py::gil_scoped_release release;
            for (long k = 0; k < every && !sim.finished(); ++k) {
                if (until && sim.time() >= *until * (1 - 1e-12))
                    break;
                sim.step(1, &watch);
            }
        }
        if (callback && !sim.finished())
            (*callback)(self);
    }
    if (const int sig = watch.signal()) // after the last step: not lost
        sim.interrupted(sig);
    if (sim.finished())
        return to_python(sim.run_to_end(&watch));
    return to_python(sim.summary());
}

void register_errors(py::module_ &m) {
    static py::exception<ehm::InputError> input_error(m, "InputError", PyExc_ValueError);
    static py::exception<ehm::RunError> run_error(m, "RunError", PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p)
                std::rethrow_exception(p);
        } catch (const ehm::InputError &e) {
            py::object err = py::handle(input_error.ptr())(e.formatted());
            err.attr("file") = e.place().file;
            err.attr("line") = e.place().line;
            err.attr("column") = e.place().column;
            err.attr("message") = std::string(e.what());
            PyErr_SetObject(input_error.ptr(), err.ptr());
        } catch (const ehm::Interrupted &e) {
            // Ctrl-C as Python's own; SIGTERM as the command line's exit status (143).
            if (e.signal() == SIGTERM)
                PyErr_SetObject(PyExc_SystemExit, py::int_(128 + e.signal()).ptr());
            else
                PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        } catch (const ehm::RunError &e) {
            PyErr_SetString(run_error.ptr(), e.what());
        }
    });
}

void bind_simulation(py::module_ &m) {
    py::class_<ehm::Simulation>(m, "Simulation")
        .def(py::init([](const ScenarioHandle &sc, const std::string &out, int threads,
                         bool quiet, bool force, bool resume) {
                 // The build (and a steady solve) without the GIL, as the steps.
                 py::gil_scoped_release release;
                 return std::make_unique<ehm::Simulation>(
                     *sc.scenario, run_options(out, threads, quiet, force, resume));
             }),
             py::arg("scenario"), py::arg("out"), py::arg("threads") = 0,
             py::arg("quiet") = false, py::arg("force") = false, py::arg("resume") = false)
        .def(
            "step",
            [](ehm::Simulation &s, long n) {
                ehm::InterruptWatch watch;
                py::gil_scoped_release release;
                const long taken = s.step(n, &watch);
                if (const int sig = watch.signal()) // after the last step: not lost
                    s.interrupted(sig);
                return taken;
            },
            py::arg("n") = 1)
        .def(
            "run",
            [](py::object self, std::optional<double> until, long every,
               std::optional<py::function> callback) {
                return run_blocks(self.cast<ehm::Simulation &>(), until, every, callback, self);
            },
            py::arg("until") = py::none(), py::arg("every") = 1,
            py::arg("callback") = py::none())
        .def_property_readonly("time", &ehm::Simulation::time)
        .def_property_readonly("steps", &ehm::Simulation::steps)
        .def_property_readonly("finished", &ehm::Simulation::finished)
        .def_property_readonly("dimension", &ehm::Simulation::dimension)
        .def_property_readonly("out", [](const ehm::Simulation &s) { return s.out().string(); })
        .def("summary", [](const ehm::Simulation &s) { return to_python(s.summary()); })
        .def("checkpoint", &ehm::Simulation::checkpoint)
        .def("field_names", &ehm::Simulation::field_names)
        .def("field", [](ehm::Simulation &s, const std::string &n) { return to_array(s.field(n)); })
        .def("positions", [](const ehm::Simulation &s) { return to_array(s.positions()); })
        .def("reference_positions",
             [](const ehm::Simulation &s) { return to_array(s.reference_positions()); })
        .def("links",
             [](const ehm::Simulation &s) {
                 const auto l = s.links();
                 py::array_t<std::int64_t> pairs({static_cast<py::ssize_t>(l.first.size()),
                                                  py::ssize_t{2}});
                 auto p = pairs.mutable_unchecked<2>();
                 for (std::size_t k = 0; k < l.first.size(); ++k)
                     p(k, 0) = l.first[k], p(k, 1) = l.second[k];
                 return py::make_tuple(pairs, py::array_t<double>(l.factor.size(),
                                                                  l.factor.data()));
             })
        .def("history_text", &ehm::Simulation::history_text);
}

} // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "The ehmsph engine (EHM-TLF-SPH): scenarios and simulations.";
    m.attr("__version__") = EHM_VERSION;
    register_errors(m);
    py::class_<ScenarioHandle>(m, "ScenarioHandle")
        .def_property_readonly("name", [](const ScenarioHandle &h) { return h.scenario->name; })
        .def_property_readonly("dimension",
                               [](const ScenarioHandle &h) { return h.scenario->dimension; })
        .def_property_readonly("source",
                               [](const ScenarioHandle &h) { return h.scenario->source; })
        .def_property_readonly("resolved",
                               [](const ScenarioHandle &h) { return ehm::resolved_text(*h.scenario); })
        .def("check", [](const ScenarioHandle &h) { return ehm::check_scenario(*h.scenario); });
    m.def("load", &load, py::arg("path_or_text"), py::arg("is_text"), py::arg("name"),
          py::arg("overrides"));
    m.def("schema_markdown", &ehm::schema_markdown);
    m.def(
        "scenario_of_run",
        [](const std::string &out) {
            auto sc = std::make_shared<const ehm::Scenario>(ehm::scenario_of_run(out));
            return py::make_tuple(ScenarioHandle{sc}, sc->document, sc->source);
        },
        py::arg("out"));
    bind_simulation(m);
}
