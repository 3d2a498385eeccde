#include "colour_maps.hpp"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>

#include <array>

namespace gransph::render {
namespace {

using Anchors = std::array<unsigned, 9>;  // 0xRRGGBB at t = 0, 1/8, ..., 1

// Nine equally spaced samples of matplotlib's viridis, plasma, inferno, magma and cividis (CC0)
// (YlOrRd: its nine classes);
// interpolated in CIELAB, which keeps the maps' perceptual uniformity between samples.
constexpr Anchors viridis = {0x440154, 0x472D7B, 0x3B528B, 0x2C728E, 0x21908C,
                             0x27AD81, 0x5DC863, 0xAADC32, 0xFDE725};
constexpr Anchors plasma = {0x0D0887, 0x4C02A1, 0x7E03A8, 0xA92395, 0xCC4678,
                            0xE56B5D, 0xF89441, 0xFDC328, 0xF0F921};
constexpr Anchors inferno = {0x000004, 0x1F0C48, 0x550F6D, 0x88226A, 0xBA3655,
                             0xE35933, 0xF98E09, 0xF8C932, 0xFCFFA4};
constexpr Anchors magma = {0x000004, 0x1C1044, 0x4F127B, 0x812581, 0xB5367A,
                           0xE55064, 0xFB8761, 0xFEC287, 0xFCFDBF};
// ColorBrewer's 9-class YlOrRd (Apache 2.0; Cynthia Brewer): light to dark, read on a grey hillshade.
constexpr Anchors ylorrd = {0xFFFFCC, 0xFFEDA0, 0xFED976, 0xFEB24C, 0xFD8D3C,
                            0xFC4E2A, 0xE31A1C, 0xBD0026, 0x800026};
constexpr Anchors cividis = {0x00224E, 0x123570, 0x3B496C, 0x575D6D, 0x707173,
                             0x8A8678, 0xA59C74, 0xC3B369, 0xFEE838};

const Anchors& anchors_of(ColourMap map) {
  switch (map) {
    case ColourMap::viridis: return viridis;
    case ColourMap::plasma: return plasma;
    case ColourMap::inferno: return inferno;
    case ColourMap::magma: return magma;
    case ColourMap::cividis: return cividis;
    case ColourMap::ylorrd: return ylorrd;
  }
  return viridis;
}

}  // namespace

vtkSmartPointer<vtkLookupTable> make_lookup_table(ColourMap map, double min, double max, bool log) {
  const Anchors& anchors = anchors_of(map);
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->SetColorSpaceToLab();
  for (size_t i = 0; i < anchors.size(); ++i) {
    const unsigned c = anchors[i];
    ctf->AddRGBPoint(i / 8.0, ((c >> 16) & 0xFF) / 255.0, ((c >> 8) & 0xFF) / 255.0,
                     (c & 0xFF) / 255.0);
  }
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  const int n = 256;
  lut->SetNumberOfTableValues(n);
  if (log) lut->SetScaleToLog10();
  lut->SetRange(min, max);
  lut->SetUseBelowRangeColor(false);
  lut->SetUseAboveRangeColor(false);
  // The table last: vtkLookupTable::Build() keeps values inserted after the last change.
  for (int i = 0; i < n; ++i) {
    double rgb[3];
    ctf->GetColor(i / double(n - 1), rgb);
    lut->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  return lut;
}

}  // namespace gransph::render
