// granfd's Python extension (_granfd): the command line in-process (the same run_command as the
// executable, the GIL released while it runs), the registry of analyses, and trajectories read
// into numpy arrays. The Python API on top of it is python/granfd/__init__.py.
#include <pybind11/iostream.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <iostream>
#include <sstream>

#include "cluster.hpp"
#include "granfd/analyze/registry.hpp"
#include "granfd/formats/arrays.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/version.hpp"
#include "run_command.hpp"

namespace py = pybind11;

namespace {

granfd::cli::Cluster& cluster() {
  static int argc = 1;
  static char name[] = "granfd";
  static char* args[] = {name, nullptr};
  static char** argv = args;
  static granfd::cli::Cluster serial(argc, argv);  // one rank: the module never initialises MPI
  // The module runs the command line's commands, whose options are flags: messages name them so.
  granfd::option_spelling() = granfd::OptionSpelling::command_line;
  return serial;
}

// (exit code, what the command printed on stdout, the one-line error). What it prints on
// std::cerr (warnings, measure's rounds, with `progress` simulate's bar) goes to sys.stderr as it
// comes, which a notebook shows.
py::tuple run(const std::vector<std::string>& args, bool progress) {
  (void)cluster();
  std::ostringstream out;
  granfd::cli::CommandResult result;
  py::scoped_estream_redirect to_python_stderr;
  granfd::cli::progress_without_a_terminal() = progress;
  {
    py::gil_scoped_release release;
    std::streambuf* saved = std::cout.rdbuf(out.rdbuf());
    try {
      std::vector<std::string> full{"granfd"};
      full.insert(full.end(), args.begin(), args.end());
      result = granfd::cli::run_command(full);
    } catch (...) {
      std::cout.rdbuf(saved);
      throw;
    }
    std::cout.rdbuf(saved);
  }
  return py::make_tuple(result.exit_code, out.str(), granfd::one_line(result.message));
}

granfd::ReaderOptions reader_options(std::optional<double> dt, std::optional<int> dimension) {
  granfd::ReaderOptions o;
  o.dt = dt;
  o.dimension = dimension;
  return o;
}

template <class T>
py::array_t<T> array(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owner = new std::vector<T>(std::move(v));  // handed to numpy: no copy
  py::capsule free_it(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owner->data(), free_it);
}

py::dict info(const std::string& path, std::optional<double> dt, std::optional<int> dimension) {
  const auto reader = granfd::open_trajectory(path, reader_options(dt, dimension));
  const auto& i = reader->info();
  py::dict d;
  d["path"] = path;
  d["n_particles"] = i.n_particles;
  d["n_frames"] = i.n_frames;
  d["dimension"] = i.dimension;
  d["stored_dimension"] = i.stored_dimension;
  d["species_names"] = i.species_names;
  d["species"] = array(std::vector<std::int32_t>(i.species), {static_cast<py::ssize_t>(i.species.size())});
  d["mass"] = array(std::vector<double>(i.mass), {static_cast<py::ssize_t>(i.mass.size())});
  d["box"] = i.box.edges;
  d["time"] = array(std::vector<double>(i.time), {static_cast<py::ssize_t>(i.time.size())});
  d["step"] = array(std::vector<std::int64_t>(i.step), {static_cast<py::ssize_t>(i.step.size())});
  std::vector<std::string> fields;
  for (auto [f, name] : {std::pair{granfd::Field::position, "position"},
                         {granfd::Field::image, "image"},
                         {granfd::Field::velocity, "velocity"},
                         {granfd::Field::malliavin_weight, "malliavin_weight"}})
    if (i.fields.contains(f)) fields.push_back(name);
  d["fields"] = fields;
  d["warnings"] = i.warnings;
  return d;
}

py::dict read_frames(const std::string& path, std::size_t first, std::optional<std::size_t> count,
                     const std::vector<std::string>& names, std::optional<double> dt, std::optional<int> dimension) {
  auto reader = granfd::open_trajectory(path, reader_options(dt, dimension));
  const auto& i = reader->info();
  if (first > i.n_frames)
    throw granfd::InputError(path + ": first = " + std::to_string(first) + " is past its " +
                             std::to_string(i.n_frames) + " frames");
  const std::size_t n = std::min(count.value_or(i.n_frames - first), i.n_frames - first);
  granfd::FieldSet fields;
  for (const auto& name : names) {
    if (name == "position")
      fields |= granfd::Field::position;
    else if (name == "image")
      fields |= granfd::Field::image;
    else if (name == "velocity")
      fields |= granfd::Field::velocity;
    else if (name == "malliavin_weight")
      fields |= granfd::Field::malliavin_weight;
    else
      throw granfd::InputError("fields: '" + name + "' is not one of position, image, velocity, malliavin_weight");
  }
  granfd::FrameBlock block;
  {
    py::gil_scoped_release release;
    block = reader->read(first, n, fields);
  }
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(i.n_particles),
                                       static_cast<py::ssize_t>(i.dimension)};
  py::dict d;
  d["time"] = array(std::move(block.time), {static_cast<py::ssize_t>(n)});
  d["step"] = array(std::move(block.step), {static_cast<py::ssize_t>(n)});
  if (fields.contains(granfd::Field::position)) d["position"] = array(std::move(block.position), shape);
  if (fields.contains(granfd::Field::image)) d["image"] = array(std::move(block.image), shape);
  if (fields.contains(granfd::Field::velocity)) d["velocity"] = array(std::move(block.velocity), shape);
  if (fields.contains(granfd::Field::malliavin_weight))
    d["malliavin_weight"] = array(std::move(block.malliavin_weight), shape);
  return d;
}

// numpy → the vectors of TrajectoryArrays (a copy: the arrays may change or go after the call).
template <class T>
std::vector<T> values(const py::array_t<T, py::array::c_style | py::array::forcecast>& a) {
  return std::vector<T>(a.data(), a.data() + a.size());
}

std::string register_arrays(const py::array_t<double, py::array::c_style | py::array::forcecast>& position,
                            std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>> velocity,
                            std::optional<std::vector<std::string>> species, std::optional<std::vector<double>> mass,
                            std::optional<std::vector<double>> box, std::optional<std::vector<double>> time,
                            std::optional<std::vector<std::int64_t>> step, std::optional<bool> unwrapped,
                            const std::string& origin, const std::string& label) {
  if (position.ndim() != 3)
    throw granfd::InputError("positions: an array of " + std::to_string(position.ndim()) +
                             " dimensions (expected T × N × d)");
  granfd::TrajectoryArrays a;
  a.n_frames = static_cast<std::size_t>(position.shape(0));
  a.n_particles = static_cast<std::size_t>(position.shape(1));
  a.dimension = static_cast<int>(position.shape(2));
  a.position = values(position);
  if (velocity) {
    if (velocity->ndim() != 3 || velocity->shape(0) != position.shape(0) || velocity->shape(1) != position.shape(1) ||
        velocity->shape(2) != position.shape(2))
      throw granfd::InputError(
          "velocities: not of the positions' shape T × N × d = " + std::to_string(position.shape(0)) + " × " +
          std::to_string(position.shape(1)) + " × " + std::to_string(position.shape(2)));
    a.velocity = values(*velocity);
  }
  if (species) a.species = std::move(*species);
  if (mass) a.mass = std::move(*mass);
  if (box) a.box = std::move(*box);
  if (time) a.time = std::move(*time);
  if (step) a.step = std::move(*step);
  a.unwrapped = unwrapped;
  a.origin = origin;
  py::gil_scoped_release release;
  return granfd::register_arrays(std::move(a), label).string();
}

}  // namespace

PYBIND11_MODULE(_granfd, m) {
  m.doc() = "granfd's extension: the command line in-process, the analyses' registry, trajectories as arrays";
  m.attr("version") = granfd::code_version;
  m.def("run", &run, py::arg("args"), py::arg("progress") = false,
        "Runs `granfd ARGS…`: (exit code, stdout, one-line error); stderr goes to sys.stderr.");
  m.def(
      "analyses",
      [] {
        std::vector<std::tuple<std::string, std::string, bool>> out;
        for (const auto& a : granfd::analyses()) out.emplace_back(a.name, a.summary, a.by_default);
        return out;
      },
      "The registry of analyses: (name, summary, run by default).");
  // The library's errors carry their exit code: the Python side raises the exception of that kind.
  static py::exception<granfd::Error> error(m, "NativeError");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const granfd::Error& e) {
      py::object code = py::int_(static_cast<int>(e.exit_code()));
      PyErr_SetObject(error.ptr(), py::make_tuple(granfd::one_line(e.what()), code).ptr());
    }
  });
  m.def("register_arrays", &register_arrays, py::arg("position"), py::arg("velocity") = py::none(),
        py::arg("species") = py::none(), py::arg("mass") = py::none(), py::arg("box") = py::none(),
        py::arg("time") = py::none(), py::arg("step") = py::none(), py::arg("unwrapped") = py::none(),
        py::arg("origin") = "arrays", py::arg("label") = "arrays",
        "Checks and registers a trajectory held in memory; returns the name that stands for it.");
  m.def(
      "release_arrays", [](const std::string& name) { granfd::release_arrays(name); }, py::arg("name"));
  m.def("info", &info, py::arg("path"), py::arg("dt") = py::none(), py::arg("dimension") = py::none());
  m.def("read", &read_frames, py::arg("path"), py::arg("first") = 0, py::arg("count") = py::none(),
        py::arg("fields") = std::vector<std::string>{"position", "velocity"}, py::arg("dt") = py::none(),
        py::arg("dimension") = py::none());
}
