// Perceptually uniform sequential colour maps, as VTK lookup tables.
#pragma once

#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

namespace gransph::render {

enum class ColourMap {
  viridis,  // dark purple -> blue -> green -> yellow (plastic strain)
  plasma,   // dark blue -> magenta -> orange -> yellow (speed)
  inferno,  // black -> purple -> red -> pale yellow (pressure)
  magma,    // black -> purple -> pink -> pale cream (displacement)
  cividis,  // dark blue -> grey -> yellow, readable with colour-vision deficiency (density)
};

// A 256-entry table over [min, max] (log10 scale if `log`; then min must be > 0). Values outside
// the range take the end colours.
vtkSmartPointer<vtkLookupTable> make_lookup_table(ColourMap map, double min, double max, bool log);

}  // namespace gransph::render
