// `import lyapkit`: the toolkit from Python (apps/python/result.h lists what is bound).
#include "apps/python/result.h"
#include "lib/version.h"

PYBIND11_MODULE(lyapkit, m) {
  m.doc() = "lyapkit: Lyapunov functions, stability domains and CCTs of GFL converter PLLs";
  lyapkit::python::bind_types(m);
  lyapkit::python::bind_commands(m);
  lyapkit::python::bind_model_file(m);
  m.attr("__version__") = lyapkit::kVersion;
}
