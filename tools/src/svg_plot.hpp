#pragma once
// Line plots as self-contained SVG files (no plotting library in Debian suits a C++ tool): linear
// or logarithmic axes, one coloured polyline per series, a legend. Used for the thesis's figures
// (`navint eval lowlevel --plot`, `navint bench recognize --plot`).

#include <string>
#include <utility>
#include <vector>

namespace navint::tools {

struct PlotSeries {
    std::string name;
    std::vector<std::pair<double, double>> points;  // (x, y), in x order
};

struct LinePlot {
    std::string title;
    std::string x_label;
    std::string y_label;
    bool log_x = false;
    bool log_y = false;
    std::string tick_suffix;  // e.g. "%"
    // Axis ranges; when lo ≥ hi they are taken from the data.
    double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
    std::vector<PlotSeries> series;
    std::vector<std::pair<std::string, double>> y_marks;  // labelled horizontal reference lines
};

std::string render_svg(const LinePlot& plot);

/// Writes the plot to `path` (FileError when it cannot).
void write_svg(const LinePlot& plot, const std::string& path);

}  // namespace navint::tools
