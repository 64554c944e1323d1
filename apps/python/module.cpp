// `import lyapkit`: the toolkit from Python (apps/python/result.h lists what is bound).
#include "apps/python/result.h"
#include "lib/version.h"

PYBIND11_MODULE(lyapkit, m) {
  m.doc() = "lyapkit: Lyapunov functions, stability domains and CCTs of GFL converter PLLs";
  lyapkit::python::bind_types(m);
  for (auto bind :
       {lyapkit::python::bind_model, lyapkit::python::bind_cct, lyapkit::python::bind_sd,
        lyapkit::python::bind_zubov, lyapkit::python::bind_ablm, lyapkit::python::bind_codegen,
        lyapkit::python::bind_atrm, lyapkit::python::bind_certify, lyapkit::python::bind_simulate})
    bind(m);
  lyapkit::python::bind_model_file(m);
  m.attr("__version__") = lyapkit::kVersion;
}
