// A heat map of the behaviour atlas as SVG: the behaviour id of every grid character over two traits,
// the others held (one slice), with axes named after the traits, ticks, one fixed colour per
// catalogue entry (by its place in the catalogue; `?` and `!` their own), a legend with each
// entry's text, and a title. Deterministic; the five XML specials escaped.
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/atlas.hpp"
#include "engine/catalogue/catalogue.hpp"

namespace ethos::render {

struct HeatMap {
    std::string scenario;     // its name
    std::string description;  // its doc
    std::string catalogue;    // the catalogue's name
    const catalogue::CatalogueInfo* entries = nullptr;
    std::vector<std::string> traits;  // names, aligned with the grid's traits
    const analysis::Grid* grid = nullptr;
    analysis::Frame frame;
    std::vector<analysis::Behaviour> cells;  // cells[y * width + x], as analysis::frame_characters
};

std::string atlas_svg(const HeatMap& map);

// A grid value as ticks and file names show it: the fewest decimals within a millionth of the
// step (`0.3` for 0.30000000000000004 on a 0.1 grid), exact when the step is 0.
std::string grid_text(double x, double step);

// `case1-boldness-5.svg`; `case1.svg` for a map without a slice.
std::string heat_map_file(const std::string& scenario, const std::vector<std::string>& traits,
                          const analysis::Grid& grid, const analysis::Slice& slice);

}  // namespace ethos::render
