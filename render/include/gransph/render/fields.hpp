// What a picture can be coloured by: the one place for the tables that the options, their help
// text, the titles and the colour bars read — the frames' particle fields (--field), and the hazard
// maps of a run on a DEM (--map: rasters in OUTDIR/maps/, a different kind: one picture per map,
// over the DEM's hillshade, not a sequence of frames).
#pragma once

#include <string>
#include <vector>

namespace gransph::render {

enum class ColourMap {
  viridis,  // dark purple -> blue -> green -> yellow (plastic strain)
  plasma,   // dark blue -> magenta -> orange -> yellow (speed)
  inferno,  // black -> purple -> red -> pale yellow (pressure)
  magma,    // black -> purple -> pink -> pale cream (displacement)
  cividis,  // dark blue -> grey -> yellow, readable with colour-vision deficiency (density)
  ylorrd,   // pale yellow -> orange -> dark red, ColorBrewer's YlOrRd (depths on a hillshade)
};

struct Field {
  const char* array;      // the frame's point array, e.g. "plastic_strain" (and the --field name)
  const char* name;       // for the title line, e.g. "plastic strain"
  const char* bar_title;  // colour-bar title with units
  const char* help;       // for --field's help text
  ColourMap map;
  int components;         // 3: drawn as its magnitude
  bool takes_log;         // --log applies
  bool from_minimum;      // the colour range starts at the sequence's minimum (else at 0, or below when negative)
};

// Every field, in the order `--field all` draws them.
const std::vector<Field>& fields();
// The field drawing `array`; throws std::runtime_error naming the fields there are.
const Field& field(const std::string& array);
// "plastic_strain, speed, ..., displacement or eta": for messages.
std::string field_names();

// A hazard map (src/io/hazard_maps.hpp writes them): OUTDIR/maps/<name>.tif.
struct HazardMap {
  const char* name;       // the file's stem and the --map name, e.g. "deposit_depth"
  const char* title;      // for the title line, e.g. "deposit depth"
  const char* bar_title;  // colour-bar title with units
  const char* help;       // for --map's help text
  ColourMap map;
  bool zero_is_empty;     // 0 means "not reached" and is left transparent (else only no-data is)
};

// Every map, in the order `--map all` draws them.
const std::vector<HazardMap>& hazard_maps();
// The map named `name`; throws std::runtime_error naming the maps there are.
const HazardMap& hazard_map(const std::string& name);
// "max_flow_height, max_speed, deposit_depth or arrival_time": for messages.
std::string hazard_map_names();

}  // namespace gransph::render
