// The fields a picture can be coloured by: the one table that the options, their help text, the
// titles and the colour bars read.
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

}  // namespace gransph::render
