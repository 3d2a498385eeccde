// The outline of a 2D frame's material: the free surface of the SPH continuum, as the ½ iso-line
// of the colour function Σ_j Δx² W(x − x_j) (for the initial column: its edges, Δx/2 beyond the
// outermost particle rows; corners rounded over about h).
#pragma once

#include "draw_data.hpp"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace gransph::render {

// World-frame polylines (z = 0); empty when the frame has no material. `spacing` is Δx.
vtkSmartPointer<vtkPolyData> material_outline(const DrawData& frame, double spacing);

}  // namespace gransph::render
