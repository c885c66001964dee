#pragma once
// The search side of droptort._droptort (python/search_bindings.cpp).
#include <pybind11/pybind11.h>

namespace droptort {

void bind_search(pybind11::module_& m);

}  // namespace droptort
