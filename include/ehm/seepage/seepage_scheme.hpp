#pragma once
// The discretisation of the seepage operator (docs/model.md): the paper's two-pass scheme
// (Eqs 4, 9, 24) or Brookshaw's single-pass Laplacian.
namespace ehm {

enum class SeepageScheme { Paper, Brookshaw };

} // namespace ehm
