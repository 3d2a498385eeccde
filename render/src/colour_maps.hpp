// Perceptually uniform sequential colour maps, as VTK lookup tables.
#pragma once

#include "gransph/render/fields.hpp"  // ColourMap

#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

namespace gransph::render {


// A 256-entry table over [min, max] (log10 scale if `log`; then min must be > 0). Values outside
// the range take the end colours.
vtkSmartPointer<vtkLookupTable> make_lookup_table(ColourMap map, double min, double max, bool log);

}  // namespace gransph::render
